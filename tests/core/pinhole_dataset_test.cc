// Pinhole-camera datasets and scenarios: the camera block of dataset.yaml and
// scenario files (calibration files referenced or inline), tracks.csv in the
// dataset folder, and the errors of each.

#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/camera_calibration.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

PinholeCamera Camera(double baseline, DistortionModel model) {
  const std::vector<double> k = model == DistortionModel::kNone ? std::vector<double>{}
                                                                : std::vector<double>{-0.28, 0.07, 2e-4, 1.7e-5};
  return PinholeCamera::Create({458.654, 457.296, 367.215, 248.375}, LensDistortion::Create(model, k).value(), 752,
                               480, Exp(Eigen::Vector3d(0.01, -0.02, 1.56)), Eigen::Vector3d(-0.02, baseline, 0.01))
      .value();
}

Dataset PinholeDataset() {
  Dataset d;
  d.config.imu = {200.0, 0.02, 0.002, 0.003, 1e-5, {}};
  d.config.camera.model = CameraModel::kPinhole;
  d.config.camera.rate_hz = 20.0;
  d.config.camera.pixel_noise = 0.75;
  d.config.camera.pinhole_cameras = {Camera(-0.06, DistortionModel::kRadialTangential),
                                     Camera(0.05, DistortionModel::kEquidistant)};
  d.config.prior = PriorSpec{1e-4, 1e-4, 1e-4};
  for (int k = 0; k < 100; ++k) d.imu.push_back({5'000'000 * k, {0.01, 0.0, -0.02}, {0.0, 0.1, 9.81}});
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 700.0);
  for (int k = 1; k < 10; ++k) {
    for (int camera = 0; camera < 2; ++camera) {
      for (int id : {3, 8, 11}) d.pixel_observations.push_back({50'000'000 * k, camera, id, {u(rng), u(rng) / 2.0}});
    }
  }
  d.landmarks = std::vector<LandmarkSpec>{{3, {1, 2, 3}, false}, {8, {4, 5, 6}, false}, {11, {-1, 0, 2}, false}};
  return d;
}

void ExpectSameCamera(const PinholeCamera& a, const PinholeCamera& b) {
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.intrinsics().fu, b.intrinsics().fu);
  EXPECT_EQ(a.intrinsics().cv, b.intrinsics().cv);
  EXPECT_EQ(a.distortion().model(), b.distortion().model());
  EXPECT_EQ(a.distortion().coefficients(), b.distortion().coefficients());
  EXPECT_EQ(a.r_b(), b.r_b());
  EXPECT_TRUE(testing::MatricesNear(a.C_bc(), b.C_bc(), 1e-15));
}

TEST(PinholeDataset, FolderRoundTripWritesTracksAndCalibrations) {
  ScratchDir dir;
  const Dataset d = PinholeDataset();
  ASSERT_TRUE(WriteDataset(dir.File("ds"), d).ok());
  for (const char* name : {"tracks.csv", "cam0_sensor.yaml", "cam1_sensor.yaml"}) {
    EXPECT_TRUE(fs::exists(dir.File("ds/") + name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir.File("ds/observations.csv")));
  const StatusOr<Dataset> read = ReadDataset(dir.File("ds"));
  ASSERT_TRUE(read.ok()) << read.status().message();
  const CameraSpec& camera = read.value().config.camera;
  EXPECT_EQ(camera.model, CameraModel::kPinhole);
  EXPECT_EQ(camera.pixel_noise, 0.75);
  ASSERT_EQ(camera.pinhole_cameras.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) ExpectSameCamera(camera.pinhole_cameras[c], d.config.camera.pinhole_cameras[c]);
  ASSERT_EQ(read.value().pixel_observations.size(), d.pixel_observations.size());
  for (std::size_t k = 0; k < d.pixel_observations.size(); ++k) {
    EXPECT_EQ(read.value().pixel_observations[k].uv, d.pixel_observations[k].uv);
    EXPECT_EQ(read.value().pixel_observations[k].camera, d.pixel_observations[k].camera);
  }
  // Written again, every file is the same text.
  ASSERT_TRUE(WriteDataset(dir.File("again"), read.value()).ok());
  for (const char* name : {"dataset.yaml", "tracks.csv", "cam0_sensor.yaml", "cam1_sensor.yaml"}) {
    EXPECT_EQ(ReadText(dir.File("again/") + name), ReadText(dir.File("ds/") + name)) << name;
  }
}

TEST(PinholeDataset, ReadForEstimationNeedsPixelObservations) {
  ScratchDir dir;
  Dataset d = PinholeDataset();
  ASSERT_TRUE(WriteDataset(dir.File("ds"), d).ok());
  EXPECT_TRUE(ReadDataset(dir.File("ds"), nullptr, DatasetUse::kEstimation).ok());
  d.pixel_observations.clear();
  ASSERT_TRUE(WriteDataset(dir.File("empty"), d).ok());
  const Status s = ReadDataset(dir.File("empty"), nullptr, DatasetUse::kEstimation).status();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("tracks.csv:1: no pixel observations"), std::string::npos) << s.message();
}

TEST(PinholeDataset, BadFilesNameTheFileAndLine) {
  ScratchDir dir;
  const std::string ds = dir.File("ds");
  ASSERT_TRUE(WriteDataset(ds, PinholeDataset()).ok());
  const std::string yaml = ReadText(ds + "/dataset.yaml");
  const auto expect_error = [&](const std::string& expected) {
    const Status s = ReadDataset(ds).status();
    ASSERT_FALSE(s.ok()) << expected;
    EXPECT_NE(s.message().find(expected), std::string::npos) << s.message();
  };
  // A calibration file the dataset names: missing, or wrong inside (both
  // places named).
  fs::rename(ds + "/cam1_sensor.yaml", ds + "/moved.yaml");
  expect_error("dataset.yaml:");
  expect_error("camera.cameras[1].sensor_yaml: " + ds + "/cam1_sensor.yaml: cannot open");
  WriteText(ds + "/cam1_sensor.yaml", Replace(ReadText(ds + "/moved.yaml"), "resolution: [752, 480]", "resolution: [752]"));
  expect_error("cam1_sensor.yaml:9:13: resolution: expected [width, height]");
  fs::rename(ds + "/moved.yaml", ds + "/cam1_sensor.yaml");
  ASSERT_TRUE(ReadDataset(ds).ok());

  WriteText(ds + "/dataset.yaml", Replace(yaml, "  pixel_noise: 0.75", "  pixel_noise: -1"));
  expect_error("camera.pixel_noise: must not be negative");
  WriteText(ds + "/dataset.yaml", Replace(yaml, "    - {sensor_yaml: cam1_sensor.yaml}\n",
                                          "    - {sensor_yaml: cam1_sensor.yaml}\n    - {sensor_yaml: cam1_sensor.yaml}\n"));
  expect_error("camera.cameras: expected one camera (monocular) or two (stereo), got 3");
  WriteText(ds + "/dataset.yaml", Replace(yaml, "{sensor_yaml: cam1_sensor.yaml}", "{kalibr_yaml: cam1_sensor.yaml}"));
  expect_error("camera.cameras[1].cam: missing required key");
  WriteText(ds + "/dataset.yaml", Replace(yaml, "  pixel_noise: 0.75", "  pixel_noise: 0.75\n  tracks: {per_frame: 5}"));
  expect_error("camera.tracks: unknown key");
  WriteText(ds + "/dataset.yaml", yaml);

  // tracks.csv: a track id not in landmarks.csv, a pixel outside camera 1's image.
  const std::string tracks = ReadText(ds + "/tracks.csv");
  WriteText(ds + "/tracks.csv", tracks + "500000000,0,4,1,1\n");
  expect_error("tracks.csv:56: column 3 (track_id): unknown track id 4");
  WriteText(ds + "/tracks.csv", tracks + "500000000,1,3,1,480\n");
  expect_error("tracks.csv:56: column 5 (v [px]): '480' is outside the image of camera 1 (752 x 480 px)");
  fs::remove(ds + "/tracks.csv");
  expect_error(ds + "/tracks.csv: missing");
}

std::string PinholeScenario(const std::string& cameras, const std::string& extra = "") {
  return "name: pinhole\n"
         "initial: {position: [0, 0, 1], velocity: [0.5, 0, 0]}\n"
         "trajectory: {kind: segments, segments: [{duration: 10, specific_force: [0, 0, 9.81]}]}\n"
         "landmarks: {random: {count: 50, min: [0, -5, -5], max: [20, 5, 5], seed: 1}}\n"
         "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
         "camera:\n  model: pinhole\n  rate_hz: 10\n  pixel_noise: 1\n  cameras:\n" +
         cameras + extra;
}

TEST(PinholeScenario, CamerasInlineOrFromFilesRelativeToTheScenario) {
  ScratchDir dir;
  ASSERT_TRUE(WriteEurocCameraYaml(dir.File("left.yaml"), Camera(0.0, DistortionModel::kRadialTangential), 20).ok());
  const std::string inline_camera =
      "    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
      "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: none}\n";
  WriteText(dir.File("s.yaml"), PinholeScenario("    - {sensor_yaml: left.yaml}\n" + inline_camera,
                                                "  tracks: {per_frame: 20, length_s: [0.5, 2], outlier_fraction: 0.1,"
                                                " range: [0.5, 30]}\n"));
  const StatusOr<Scenario> s = LoadScenarioFile(dir.File("s.yaml"));
  ASSERT_TRUE(s.ok()) << s.status().message();
  const CameraSpec& c = s.value().camera;
  ASSERT_EQ(c.pinhole_cameras.size(), 2u);
  ExpectSameCamera(c.pinhole_cameras[0], Camera(0.0, DistortionModel::kRadialTangential));
  // The inline camera looks along the body x axis (forward), image x to the right (-y).
  EXPECT_TRUE(testing::MatricesNear(c.pinhole_cameras[1].C_bc().col(2), Eigen::Vector3d(1, 0, 0), 1e-15));
  EXPECT_TRUE(testing::MatricesNear(c.pinhole_cameras[1].C_bc().col(0), Eigen::Vector3d(0, -1, 0), 1e-15));
  EXPECT_EQ(c.pinhole_cameras[1].r_b(), Eigen::Vector3d(0.1, 0, 0));
  EXPECT_EQ(c.tracks.per_frame, 20);
  EXPECT_EQ(c.tracks.min_length_s, 0.5);
  EXPECT_EQ(c.tracks.max_length_s, 2.0);
  EXPECT_EQ(c.tracks.outlier_fraction, 0.1);
  EXPECT_EQ(c.tracks.min_range, 0.5);
  EXPECT_EQ(c.tracks.max_range, 30.0);
}

TEST(PinholeScenario, BadCameraBlocksNameTheLineAndKey) {
  const std::string camera = "    - {sensor_yaml: nowhere.yaml}\n";
  const std::string inline_camera =
      "    - {T_BS: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
      "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: none}\n";
  const struct {
    std::string text;
    std::string expected;
  } cases[] = {
      {PinholeScenario(camera), "s.yaml:11:21: camera.cameras[0].sensor_yaml: nowhere.yaml: cannot open"},
      {PinholeScenario(inline_camera, "  tracks: {length_s: [3, 1]}\n"), "camera.tracks.length_s: low must not exceed high"},
      {PinholeScenario(inline_camera, "  tracks: {outlier_fraction: 0.7}\n"), "camera.tracks.outlier_fraction:"},
      {PinholeScenario(inline_camera, "  tracks: {per_frame: 0}\n"), "camera.tracks.per_frame: must be in [1, 100000]"},
      {PinholeScenario(inline_camera, "  fov_half_angle_deg: 30\n"), "camera.fov_half_angle_deg: unknown key"},
      {PinholeScenario(Replace(inline_camera, "distortion_model: none", "distortion_model: none, rate_hz: 4")),
       "camera.cameras[0].rate_hz: unknown key"},
      {PinholeScenario(Replace(inline_camera, "[1, 0, 0, 0, 0, 1", "[1, 0, 0, 0, 0, -1")),
       "camera.cameras[0].T_BS: the rotation block is not a rotation"},
      {PinholeScenario(inline_camera) + "visibility: [[1]]\n", "visibility: not with a pinhole camera"},
  };
  for (const auto& c : cases) {
    const StatusOr<Scenario> s = LoadScenarioFromString(c.text, "s.yaml");
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_EQ(s.status().message().rfind("s.yaml:", 0), 0u) << s.status().message();
    EXPECT_NE(s.status().message().find(c.expected), std::string::npos) << s.status().message();
  }
}

}  // namespace
}  // namespace obslam
