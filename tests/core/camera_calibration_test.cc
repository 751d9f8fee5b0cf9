#include "obslam/core/camera_calibration.h"

#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::BadInput;
using testing::ScratchDir;
using testing::WriteText;

std::string EurocCameraPath(const char* name) {
  return testing::SharedDataPath(std::string("euroc/") + name);
}

// An EuRoC-form sensor.yaml; `replace` swaps one line's text for another.
std::string EurocYaml(const std::string& from = "", const std::string& to = "") {
  std::string text =
      "%YAML:1.0\n"
      "sensor_type: camera\n"
      "comment: test camera\n"
      "T_BS:\n"
      "  cols: 4\n"
      "  rows: 4\n"
      "  data: [0.0, -1.0, 0.0, 0.05,\n"
      "         1.0, 0.0, 0.0, -0.02,\n"
      "         0.0, 0.0, 1.0, 0.01,\n"
      "         0.0, 0.0, 0.0, 1.0]\n"
      "rate_hz: 20\n"
      "resolution: [752, 480]\n"
      "camera_model: pinhole\n"
      "intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
      "distortion_model: radial-tangential\n"
      "distortion_coefficients: [-0.28, 0.07, 0.0002, 1.7e-05]\n";
  if (!from.empty()) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST(CameraCalibration, ReadsTheRealEurocStereoCalibration) {
  if (!std::filesystem::exists(EurocCameraPath("cam0_sensor.yaml"))) {
    GTEST_SKIP() << "EuRoC calibration not found at " << EurocCameraPath("")
                 << " (set OBSLAM_DATA_DIR); skipping";
  }
  const StatusOr<PinholeCamera> cam0 = ReadEurocCameraYaml(EurocCameraPath("cam0_sensor.yaml"));
  const StatusOr<PinholeCamera> cam1 = ReadEurocCameraYaml(EurocCameraPath("cam1_sensor.yaml"));
  ASSERT_TRUE(cam0.ok()) << cam0.status().message();
  ASSERT_TRUE(cam1.ok()) << cam1.status().message();
  EXPECT_EQ(cam0.value().width(), 752);
  EXPECT_EQ(cam0.value().height(), 480);
  EXPECT_EQ(cam0.value().intrinsics().fu, 458.654);
  EXPECT_EQ(cam1.value().intrinsics().cv, 255.238);
  EXPECT_EQ(cam0.value().distortion().model(), DistortionModel::kRadialTangential);
  EXPECT_EQ(cam1.value().distortion().coefficients()[3], -3.55590700e-05);
  EXPECT_EQ(cam0.value().r_b(), Eigen::Vector3d(-0.0216401454975, -0.064676986768, 0.00981073058949));
  // The stereo pair: parallel optical axes (within 1 degree; both near the
  // IMU's z axis), side by side 11 cm apart along the cameras' common x axis.
  EXPECT_GT(cam0.value().C_bc().col(2).dot(cam1.value().C_bc().col(2)), std::cos(M_PI / 180.0));
  EXPECT_GT(cam0.value().C_bc().col(2).z(), 0.999);
  const Eigen::Vector3d baseline_c0 =
      cam0.value().C_bc().transpose() * (cam1.value().r_b() - cam0.value().r_b());
  EXPECT_NEAR(baseline_c0.norm(), 0.110, 0.001);
  EXPECT_GT(baseline_c0.x(), 0.99 * baseline_c0.norm());
}

TEST(CameraCalibration, WrittenSensorYamlReadsBackTheSameCamera) {
  ScratchDir dir;
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const DistortionModel model = trial % 3 == 0   ? DistortionModel::kNone
                                  : trial % 3 == 1 ? DistortionModel::kRadialTangential
                                                   : DistortionModel::kEquidistant;
    std::vector<double> k;
    for (int i = 0; i < CoefficientCount(model); ++i) k.push_back(0.05 * n(rng));
    const PinholeCamera camera =
        PinholeCamera::Create({200.0 + 800.0 * u(rng), 200.0 + 800.0 * u(rng), 300.0 * u(rng) + 100.0,
                               200.0 * u(rng) + 100.0},
                              LensDistortion::Create(model, k).value(), 100 + trial * 37,
                              80 + trial * 11, Exp(Eigen::Vector3d(n(rng), n(rng), n(rng))),
                              Eigen::Vector3d(0.1 * n(rng), 0.1 * n(rng), 0.1 * n(rng)))
            .value();
    const std::string path = dir.File("cam.yaml");
    ASSERT_TRUE(WriteEurocCameraYaml(path, camera, 20.0).ok());
    const StatusOr<PinholeCamera> back = ReadEurocCameraYaml(path);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(back.value().width(), camera.width());
    EXPECT_EQ(back.value().height(), camera.height());
    EXPECT_EQ(back.value().intrinsics().fu, camera.intrinsics().fu);
    EXPECT_EQ(back.value().intrinsics().cv, camera.intrinsics().cv);
    EXPECT_EQ(back.value().distortion().model(), model);
    EXPECT_EQ(back.value().distortion().coefficients(), camera.distortion().coefficients());
    EXPECT_EQ(back.value().r_b(), camera.r_b());
    // The reader re-orthonormalises: a rotation moves by rounding only.
    EXPECT_TRUE(testing::MatricesNear(back.value().C_bc(), camera.C_bc(), 1e-15));
  }
}

TEST(CameraCalibration, ReadsKalibrCamchainWithTheImuToCameraTransformInverted) {
  ScratchDir dir;
  // T_BS of each camera, and the camchain written from T_cam_imu = T_BS^-1.
  const Eigen::Matrix3d C_bc0 = Exp(Eigen::Vector3d(0.1, -1.5, 0.2));
  const Eigen::Vector3d r_b0(0.05, -0.02, 0.01);
  const Eigen::Matrix3d C_bc1 = Exp(Eigen::Vector3d(0.12, -1.49, 0.21));
  const Eigen::Vector3d r_b1(0.05, 0.09, 0.012);
  auto rows = [](const Eigen::Matrix3d& C_bc, const Eigen::Vector3d& r_b) {
    const Eigen::Matrix3d C_cb = C_bc.transpose();
    const Eigen::Vector3d r_c = -C_cb * r_b;
    std::string text = "  T_cam_imu:\n";
    char line[256];
    for (int i = 0; i < 3; ++i) {
      std::snprintf(line, sizeof line, "  - [%.17g, %.17g, %.17g, %.17g]\n", C_cb(i, 0), C_cb(i, 1),
                    C_cb(i, 2), r_c[i]);
      text += line;
    }
    return text + "  - [0.0, 0.0, 0.0, 1.0]\n";
  };
  const std::string camchain =
      "cam0:\n" + rows(C_bc0, r_b0) +
      "  cam_overlaps: [1]\n  camera_model: pinhole\n"
      "  distortion_coeffs: [0.0034, 0.0007, -0.0020, 0.0002]\n  distortion_model: equidistant\n"
      "  intrinsics: [190.97, 190.97, 254.93, 256.89]\n  resolution: [512, 512]\n"
      "  rostopic: /cam0/image_raw\n  timeshift_cam_imu: 0.0001\n"
      "cam1:\n" + rows(C_bc1, r_b1) +
      "  T_cn_cnm1:\n  - [1.0, 0.0, 0.0, -0.1]\n  - [0.0, 1.0, 0.0, 0.0]\n  - [0.0, 0.0, 1.0, 0.0]\n"
      "  - [0.0, 0.0, 0.0, 1.0]\n  camera_model: pinhole\n  distortion_coeffs: [-0.28, 0.07, 0.0, 0.0]\n"
      "  distortion_model: radtan\n  intrinsics: [458.0, 457.0, 367.0, 248.0]\n  resolution: [752, 480]\n";
  const std::string path = dir.File("camchain-imucam.yaml");
  WriteText(path, camchain);
  const StatusOr<PinholeCamera> cam0 = ReadKalibrCamera(path, "cam0");
  const StatusOr<PinholeCamera> cam1 = ReadKalibrCamera(path, "cam1");
  ASSERT_TRUE(cam0.ok()) << cam0.status().message();
  ASSERT_TRUE(cam1.ok()) << cam1.status().message();
  EXPECT_TRUE(testing::MatricesNear(cam0.value().C_bc(), C_bc0, 1e-15));
  EXPECT_TRUE(testing::MatricesNear(cam0.value().r_b(), r_b0, 1e-15));
  EXPECT_TRUE(testing::MatricesNear(cam1.value().C_bc(), C_bc1, 1e-15));
  EXPECT_TRUE(testing::MatricesNear(cam1.value().r_b(), r_b1, 1e-15));
  EXPECT_EQ(cam0.value().distortion().model(), DistortionModel::kEquidistant);
  EXPECT_EQ(cam1.value().distortion().model(), DistortionModel::kRadialTangential);
  EXPECT_EQ(cam1.value().width(), 752);

  const StatusOr<PinholeCamera> cam2 = ReadKalibrCamera(path, "cam2");
  ASSERT_FALSE(cam2.ok());
  EXPECT_NE(cam2.status().message().find("no camera 'cam2'"), std::string::npos);

  // A camera-only calibration has no T_cam_imu.
  WriteText(path, "cam0:\n  camera_model: pinhole\n  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]\n"
                  "  distortion_model: radtan\n  intrinsics: [458.0, 457.0, 367.0, 248.0]\n"
                  "  resolution: [752, 480]\n");
  const StatusOr<PinholeCamera> camera_only = ReadKalibrCamera(path, "cam0");
  ASSERT_FALSE(camera_only.ok());
  EXPECT_NE(camera_only.status().message().find("cam0.T_cam_imu: missing"), std::string::npos)
      << camera_only.status().message();
}

TEST(CameraCalibration, BadSensorYamlNamesTheLineAndField) {
  ScratchDir dir;
  const std::vector<BadInput> cases = {
      {EurocYaml("sensor_type: camera", "sensor_type: imu"), ":2:", "sensor_type: this is not a camera"},
      {EurocYaml("camera_model: pinhole", "camera_model: omni"), ":13:", "only pinhole cameras"},
      {EurocYaml("[458.654, 457.296, 367.215, 248.375]", "[458.654, 457.296, 367.215]"), ":14:",
       "intrinsics: expected a list of 4 numbers, got 3"},
      {EurocYaml("[458.654, 457.296", "[-458.654, 457.296"), ":14:", "intrinsics: the focal lengths"},
      {EurocYaml("[752, 480]", "[0, 480]"), ":12:", "resolution: width and height"},
      {EurocYaml("[752, 480]", "[752.5, 480]"), ":12:", "resolution[0]: expected an integer"},
      {EurocYaml("radial-tangential", "fov"), ":15:", "unknown distortion model 'fov'"},
      {EurocYaml(", 1.7e-05]", "]"), ":16:", "takes 4 coefficients, got 3"},
      {EurocYaml("0.0, 0.0, 0.0, 1.0]", "0.0, 0.0, 0.5, 1.0]"), ":7:", "T_BS: the bottom row"},
      {EurocYaml("0.0, -1.0, 0.0, 0.05", "0.0, -1.0, 0.1, 0.05"), ":7:", "T_BS: the rotation block is not a rotation"},
      {EurocYaml("  rows: 4", "  rows: 3"), ":6:", "T_BS.rows: a camera-to-body transform is 4x4"},
      {EurocYaml("         0.0, 0.0, 0.0, 1.0]", "         0.0, 0.0, 0.0]"), ":7:", "T_BS.data: expected a list of 16 numbers"},
      {EurocYaml("intrinsics:", "intrinsic:"), ":2:", "intrinsics: missing required key"},
      {"[1, 2]\n", ":1:", "expected a map"},
  };
  testing::ExpectRejected(cases, dir.File("cam0_sensor.yaml"),
                          [](const std::string& p) { return ReadEurocCameraYaml(p).status(); });
}

TEST(CameraCalibration, CorruptedSensorYamlNeverCrashes) {
  ScratchDir dir;
  const int accepted = testing::FuzzReader(EurocYaml(), dir.File("cam.yaml"), 400, 17,
                                           [](const std::string& p) {
                                             const StatusOr<PinholeCamera> c = ReadEurocCameraYaml(p);
                                             if (c.ok()) {
                                               EXPECT_GT(c.value().intrinsics().fu, 0.0);
                                             }
                                             return c.status();
                                           });
  EXPECT_LT(accepted, 400);
}

}  // namespace
}  // namespace obslam
