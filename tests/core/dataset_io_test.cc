// dataset.yaml and dataset folders: exact round trips (degree-valued keys to
// 1e-15 relative), a fixed-point text, errors naming file, line and key, and
// WriteDataset leaving no partial output.

#include "obslam/core/dataset_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/so3.h"

namespace obslam {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

constexpr double kDegreeTolerance = 1e-15;  // relative, for values the file holds in degrees
// The attitude is written as roll, pitch, yaw to 12 decimals of a degree
// (sensor_yaml.h): the matrix read back agrees to this, for |pitch| < 72 deg.
constexpr double kAttitudeTolerance = 5e-14;
constexpr double kMaxPitch = 1.2;  // [rad], keeps the full 12 decimals

// Full-mantissa doubles of many magnitudes below max_abs (the plausible
// range, plausible_ranges.h) that YAML parsing accepts (no subnormals);
// positive ones at least 1e-12 (the smallest plausible variance).
double YamlDouble(std::mt19937* rng, double max_abs, bool positive = false) {
  std::uniform_real_distribution<double> mantissa(positive ? 0.1 : -1.0, 1.0);
  std::uniform_int_distribution<int> exponent(positive ? -11 : -20, static_cast<int>(std::log10(max_abs)));
  return mantissa(*rng) * std::pow(10.0, exponent(*rng));
}

Eigen::Vector3d YamlVector(std::mt19937* rng, double max_abs) {
  return {YamlDouble(rng, max_abs), YamlDouble(rng, max_abs), YamlDouble(rng, max_abs)};
}

DatasetConfig RandomConfig(std::mt19937* rng, CameraModel model, bool optional_sections) {
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::uniform_real_distribution<double> rate(1.0, 1000.0);
  DatasetConfig c;
  c.gravity = 9.80665 + 0.01 * angle(*rng);
  c.initial.p_n = YamlVector(rng, 1e7);
  c.initial.v_n = YamlVector(rng, 1e4);
  c.initial.C_nb = RotationFromRpy({angle(*rng), angle(*rng) * kMaxPitch / 3.0, angle(*rng)});
  c.imu.rate_hz = rate(*rng);
  c.imu.accel_noise = YamlDouble(rng, 100.0, true);
  c.imu.gyro_noise = YamlDouble(rng, 1.0, true);
  c.imu.accel_bias_random_walk = YamlDouble(rng, 10.0, true);
  c.imu.gyro_bias_random_walk = YamlDouble(rng, 1.0, true);
  c.camera.model = model;
  c.camera.rate_hz = rate(*rng);
  c.camera.range_noise = model == CameraModel::kRangeBearingElevation ? YamlDouble(rng, 1e4, true) : 0.0;
  c.camera.bearing_noise_rad =
      model == CameraModel::kRangeBearingElevation ? YamlDouble(rng, 1.0, true) : 0.0;
  c.camera.elevation_noise_rad =
      model == CameraModel::kRangeBearingElevation ? YamlDouble(rng, 1.0, true) : 0.0;
  c.camera.position_noise = model == CameraModel::kRelativePosition ? YamlDouble(rng, 1e4, true) : 0.0;
  c.camera.mount_axis_b = Eigen::Vector3d(angle(*rng), angle(*rng), angle(*rng)).normalized();
  if (optional_sections) {
    c.camera.fov_half_angle_rad = 0.5 + angle(*rng) / 7.0;
    c.prior = PriorSpec{YamlDouble(rng, 1e14, true), YamlDouble(rng, 1e8, true), YamlDouble(rng, 10.0, true)};
    c.landmark_prior_var = YamlDouble(rng, 1e14, true);
    c.biases = ImuBiases{YamlVector(rng, 100.0), YamlVector(rng, 1.0)};
    c.bias_prior = BiasPriorSpec{YamlDouble(rng, 1e4, true), YamlDouble(rng, 10.0, true)};
  }
  return c;
}

void ExpectNearRelative(double actual, double expected, const char* what) {
  EXPECT_LE(std::abs(actual - expected), kDegreeTolerance * std::abs(expected))
      << what << ": " << actual << " vs " << expected;
}

void ExpectSameConfig(const DatasetConfig& a, const DatasetConfig& b) {
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.initial.p_n, b.initial.p_n);
  EXPECT_EQ(a.initial.v_n, b.initial.v_n);
  EXPECT_LE((a.initial.C_nb - b.initial.C_nb).cwiseAbs().maxCoeff(), kAttitudeTolerance);
  EXPECT_EQ(a.imu.rate_hz, b.imu.rate_hz);
  EXPECT_EQ(a.imu.accel_noise, b.imu.accel_noise);
  ExpectNearRelative(a.imu.gyro_noise, b.imu.gyro_noise, "imu.gyro_noise");
  EXPECT_EQ(a.imu.accel_bias_random_walk, b.imu.accel_bias_random_walk);
  ExpectNearRelative(a.imu.gyro_bias_random_walk, b.imu.gyro_bias_random_walk,
                     "gyro_bias_random_walk");
  EXPECT_EQ(a.camera.model, b.camera.model);
  EXPECT_EQ(a.camera.rate_hz, b.camera.rate_hz);
  EXPECT_EQ(a.camera.range_noise, b.camera.range_noise);
  ExpectNearRelative(a.camera.bearing_noise_rad, b.camera.bearing_noise_rad, "bearing_noise");
  ExpectNearRelative(a.camera.elevation_noise_rad, b.camera.elevation_noise_rad, "elevation_noise");
  EXPECT_EQ(a.camera.position_noise, b.camera.position_noise);
  ASSERT_EQ(a.camera.fov_half_angle_rad.has_value(), b.camera.fov_half_angle_rad.has_value());
  if (a.camera.fov_half_angle_rad) {
    ExpectNearRelative(*a.camera.fov_half_angle_rad, *b.camera.fov_half_angle_rad, "fov");
  }
  // Normalised on reading, like a quaternion.
  EXPECT_LE((a.camera.mount_axis_b - b.camera.mount_axis_b).cwiseAbs().maxCoeff(),
            kDegreeTolerance);
  ASSERT_EQ(a.prior.has_value(), b.prior.has_value());
  if (a.prior) {
    EXPECT_EQ(a.prior->position_var, b.prior->position_var);
    EXPECT_EQ(a.prior->velocity_var, b.prior->velocity_var);
    EXPECT_EQ(a.prior->attitude_var, b.prior->attitude_var);
  }
  EXPECT_EQ(a.landmark_prior_var, b.landmark_prior_var);
  ASSERT_EQ(a.biases.has_value(), b.biases.has_value());
  if (a.biases) {
    EXPECT_EQ(a.biases->accel, b.biases->accel);
    for (int i = 0; i < 3; ++i)
      ExpectNearRelative(a.biases->gyro[i], b.biases->gyro[i], "biases.gyro");
  }
  ASSERT_EQ(a.bias_prior.has_value(), b.bias_prior.has_value());
  if (a.bias_prior) {
    EXPECT_EQ(a.bias_prior->accel_var, b.bias_prior->accel_var);
    EXPECT_EQ(a.bias_prior->gyro_var, b.bias_prior->gyro_var);
  }
}

TEST(DatasetConfig, RoundTripIsExactAndTextIsAFixedPoint) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const CameraModel model =
        trial % 2 == 0 ? CameraModel::kRelativePosition : CameraModel::kRangeBearingElevation;
    DatasetConfig config = RandomConfig(&rng, model, trial % 4 < 2);
    while (trial % 5 == 0) {  // an attitude that is not RotationFromRpy of anything
      std::normal_distribution<double> n;
      config.initial.C_nb =
          Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
      if (std::abs(RpyFromRotation(config.initial.C_nb).y()) < kMaxPitch) break;
    }
    const std::string text = DatasetConfigYaml(config);
    const StatusOr<DatasetConfig> read = ParseDatasetConfig(text, "dataset.yaml");
    ASSERT_TRUE(read.ok()) << read.status().message() << "\n" << text;
    ExpectSameConfig(read.value(), config);
    EXPECT_EQ(DatasetConfigYaml(read.value()), text);
  }
}

TEST(DatasetConfig, AttitudeTextIsStableUpToGimbalLock) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> angle(-3.1, 3.1);
  const double kDeg = 3.14159265358979323846 / 180.0;
  for (double pitch_deg : {0.0, 45.0, 75.0, -85.0, 89.0, 89.9, -89.99, 89.999, 90.0, -90.0}) {
    for (int trial = 0; trial < 100; ++trial) {
      DatasetConfig c;
      c.initial.C_nb = RotationFromRpy({angle(rng), pitch_deg * kDeg, angle(rng)});
      const std::string text = DatasetConfigYaml(c);
      const DatasetConfig read = ParseDatasetConfig(text, "d.yaml").value();
      ASSERT_EQ(DatasetConfigYaml(read), text) << "pitch " << pitch_deg;
      // Towards gimbal lock roll and yaw are held to fewer decimals: about
      // 1e-13 rad / cos(pitch), and 1e-6 deg at the least.
      const double tolerance =
          std::min(std::max(kAttitudeTolerance, 1e-13 / std::cos(pitch_deg * kDeg)), 2e-8);
      EXPECT_LE((read.initial.C_nb - c.initial.C_nb).cwiseAbs().maxCoeff(), tolerance)
          << "pitch " << pitch_deg;
    }
  }
  DatasetConfig level;
  level.initial.C_nb = RotationFromRpy(Eigen::Vector3d(0.5, -2.0, 30.0) * kDeg);
  EXPECT_NE(DatasetConfigYaml(level).find("  attitude_rpy_deg: [0.5, -2, 30]  #"),
            std::string::npos)
      << DatasetConfigYaml(level);
}

TEST(DatasetConfig, TextIsCommentedAndNumbersAreNotTruncated) {
  DatasetConfig c;
  c.gravity = 9.806650000000001;
  c.imu.rate_hz = 200;
  c.imu.accel_noise = 0.12345678901234568;
  c.imu.gyro_noise = 0.1 * 3.14159265358979323846 / 180.0;
  c.camera.position_noise = 1e-9;
  c.landmark_prior_var = 1e9;
  const std::string text = DatasetConfigYaml(c);
  EXPECT_EQ(text.rfind("# obslam dataset configuration (dataset.yaml)", 0), 0u) << text;
  EXPECT_NE(text.find("gravity: 9.806650000000001  # [m/s^2]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  accel_noise: 0.12345678901234568  # [m/s^2] per sample, 1 sigma\n"),
            std::string::npos);
  EXPECT_NE(text.find("  gyro_noise_deg_s: 0.1  # [deg/s]"), std::string::npos) << text;
  EXPECT_NE(text.find("  position_noise: 1e-09"), std::string::npos) << text;
  EXPECT_NE(text.find("landmark_prior_var: 1e+09"), std::string::npos) << text;
  EXPECT_EQ(text.find("prior:"), std::string::npos);  // absent optional sections are not written
  EXPECT_EQ(text.find("biases:"), std::string::npos);
}

TEST(DatasetConfig, DefaultsOfOptionalKeys) {
  const DatasetConfig c =
      ParseDatasetConfig(
          "initial: {position: [1, 2, 3], velocity: [0, 0, 0]}\n"
          "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
          "camera: {model: relative_position, rate_hz: 25, position_noise: 0.1}\n",
          "d.yaml")
          .value();
  EXPECT_EQ(c.gravity, 9.81);
  EXPECT_FALSE(c.prior.has_value());
  EXPECT_FALSE(c.landmark_prior_var.has_value());
  EXPECT_FALSE(c.biases.has_value());
  EXPECT_TRUE(c.initial.C_nb.isIdentity(0.0));
  EXPECT_EQ(c.initial.p_n, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(c.imu.accel_bias_random_walk, 0.0);
}

const char kValidYaml[] = R"(gravity: 9.81
initial: {position: [0, 0, 100], velocity: [0, 0.1, 0]}
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}
camera: {model: relative_position, rate_hz: 25, position_noise: 0.1}
prior: {position_var: 1, velocity_var: 1, attitude_var: 0.0873}
landmark_prior_var: 1.0e9
biases: {accel: [0, 0, 0.1], gyro_deg_s: [0, 0, 1]}
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

TEST(DatasetConfig, BadFilesNameFileLineColumnAndKey) {
  ScratchDir dir;
  const std::string path = dir.File("dataset.yaml");
  const StatusOr<DatasetConfig> valid = ParseDatasetConfig(kValidYaml, path);
  ASSERT_TRUE(valid.ok()) << valid.status().message();
  EXPECT_EQ(valid.value().biases->gyro,
            Eigen::Vector3d(0, 0, 1.0 * 3.14159265358979323846 / 180.0));
  const std::vector<testing::BadInput> cases = {
      {Replace(kValidYaml, "gravity: 9.81", "gravity: -1"),
       ":1:10: ", "gravity: must be positive, got -1"},
      {Replace(kValidYaml, "gravity: 9.81", "gravity: 9.81\nname: x"),
       ":2:1: ", "name: unknown key"},
      {Replace(kValidYaml, "gyro_noise_deg_s: 0.1}",
               "gyro_noise_deg_s: 0.1, accel_bias: [0, 0, 0]}"),
       ":3:", "imu.accel_bias: unknown key"},
      {Replace(kValidYaml, "rate_hz: 100", "rate_hz: fast"),
       ":3:", "imu.rate_hz: expected a number, got 'fast'"},
      {Replace(kValidYaml, "gyro_deg_s: [0, 0, 1]", "gyro: [0, 0, 1]"),
       ":7:", "biases.gyro: unknown key"},
      {Replace(kValidYaml, "accel: [0, 0, 0.1]", "accel: [0, 0]"),
       ":7:", "biases.accel: expected a list of 3 numbers"},
      {Replace(kValidYaml, "camera: {model: relative_position, rate_hz: 25, position_noise: 0.1}\n",
               ""),
       ":1:", "camera: missing required key"},
      {Replace(kValidYaml, "landmark_prior_var: 1.0e9", "landmark_prior_var: 0"),
       ":6:", "landmark_prior_var: must be positive"},
      {Replace(kValidYaml, "model: relative_position", "model: range_bearing_elevation"),
       ":4:", "camera.position_noise: unknown key"},
      {Replace(kValidYaml, "attitude_var: 0.0873", "attitude_var: nan"),
       ":5:", "prior.attitude_var: must be finite"},
      {Replace(kValidYaml, "velocity: [0, 0.1, 0]",
               "velocity: [0, 0.1, 0], attitude_rpy_deg: [0, x, 0]"),
       ":2:", "initial.attitude_rpy_deg[1]: expected a number, got 'x'"},
      {"", ": ", "document: expected a map of dataset keys"},
      {"gravity: [", ":", "not valid YAML"},
  };
  testing::ExpectRejected(cases, path,
                          [](const std::string& p) { return ReadDatasetConfig(p).status(); });
  EXPECT_EQ(ReadDatasetConfig(dir.File("none.yaml")).status().message(),
            dir.File("none.yaml") + ": cannot open: No such file or directory");
}

Dataset SmallDataset(CameraModel model) {
  std::mt19937 rng(12);
  Dataset d;
  d.config = RandomConfig(&rng, model, true);
  d.config.imu.rate_hz = 200.0;  // the log's rate (a disagreement is a warning)
  for (int k = 0; k < 50; ++k) {
    d.imu.push_back({5'000'000 * k, YamlVector(&rng, 100.0), YamlVector(&rng, 1e3)});
  }
  for (int k = 0; k < 10; ++k) {
    for (int id : {2, 5})
      d.observations.push_back({40'000'000 * k, id, {10.0 + k, 0.25 * id, -0.5}});
  }
  d.landmarks = std::vector<LandmarkSpec>{{2, {0, 10, 0}, false}, {5, {100, 20, 0}, true}};
  d.position_fixes = {{0, {0.25, -1.5, 100.125}, 0.5}, {1'000'000'000, {1.0 / 3.0, 2.0, 99.0}, 1.5}};
  d.groundtruth = std::vector<StampedPose>{
      {0, {0, 0, 100}, Eigen::Quaterniond::Identity()},
      {1'000'000'001, {0.1, 0.2, 100}, Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5)}};
  ImuBiases b;
  b.accel = YamlVector(&rng, 100.0);
  b.gyro = YamlVector(&rng, 10.0);
  d.groundtruth_states = std::vector<GroundTruthState>{
      {0, {0, 0, 100}, Eigen::Quaterniond::Identity(), {0, 0.1, 0}, b},
      {1'000'000'001, {0.1, 0.2, 100}, Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5), YamlVector(&rng, 1e4), b}};
  return d;
}

void ExpectSameDataset(const Dataset& a, const Dataset& b) {
  ExpectSameConfig(a.config, b.config);
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (std::size_t k = 0; k < a.imu.size(); ++k) {
    EXPECT_EQ(a.imu[k].t_ns, b.imu[k].t_ns);
    EXPECT_EQ(a.imu[k].omega_b, b.imu[k].omega_b);
    EXPECT_EQ(a.imu[k].f_b, b.imu[k].f_b);
  }
  ASSERT_EQ(a.observations.size(), b.observations.size());
  for (std::size_t k = 0; k < a.observations.size(); ++k) {
    EXPECT_EQ(a.observations[k].t_ns, b.observations[k].t_ns);
    EXPECT_EQ(a.observations[k].landmark_id, b.observations[k].landmark_id);
    EXPECT_EQ(a.observations[k].z, b.observations[k].z);
  }
  ASSERT_EQ(a.landmarks.has_value(), b.landmarks.has_value());
  if (a.landmarks) {
    ASSERT_EQ(a.landmarks->size(), b.landmarks->size());
    ASSERT_EQ(a.position_fixes.size(), b.position_fixes.size());
    for (std::size_t i = 0; i < a.position_fixes.size(); ++i) {
      EXPECT_EQ(a.position_fixes[i].t_ns, b.position_fixes[i].t_ns);
      EXPECT_EQ(a.position_fixes[i].p_n, b.position_fixes[i].p_n);
      EXPECT_EQ(a.position_fixes[i].sigma, b.position_fixes[i].sigma);
    }
    for (std::size_t i = 0; i < a.landmarks->size(); ++i) {
      EXPECT_EQ((*a.landmarks)[i].id, (*b.landmarks)[i].id);
      EXPECT_EQ((*a.landmarks)[i].m_n, (*b.landmarks)[i].m_n);
      EXPECT_EQ((*a.landmarks)[i].known, (*b.landmarks)[i].known);
    }
  }
  ASSERT_EQ(a.groundtruth.has_value(), b.groundtruth.has_value());
  if (a.groundtruth) {
    ASSERT_EQ(a.groundtruth->size(), b.groundtruth->size());
    for (std::size_t k = 0; k < a.groundtruth->size(); ++k) {
      EXPECT_EQ((*a.groundtruth)[k].t_ns, (*b.groundtruth)[k].t_ns);
      EXPECT_EQ((*a.groundtruth)[k].p_n, (*b.groundtruth)[k].p_n);
      EXPECT_EQ((*a.groundtruth)[k].q_nb.coeffs(), (*b.groundtruth)[k].q_nb.coeffs());
    }
  }
  ASSERT_EQ(a.groundtruth_states.has_value(), b.groundtruth_states.has_value());
  if (a.groundtruth_states) {
    ASSERT_EQ(a.groundtruth_states->size(), b.groundtruth_states->size());
    for (std::size_t k = 0; k < a.groundtruth_states->size(); ++k) {
      const GroundTruthState& x = (*a.groundtruth_states)[k];
      const GroundTruthState& y = (*b.groundtruth_states)[k];
      EXPECT_EQ(x.t_ns, y.t_ns);
      EXPECT_EQ(x.p_n, y.p_n);
      EXPECT_EQ(x.q_nb.coeffs(), y.q_nb.coeffs());
      EXPECT_EQ(x.v_n, y.v_n);
      EXPECT_EQ(x.biases.accel, y.biases.accel);
      EXPECT_EQ(x.biases.gyro, y.biases.gyro);
    }
  }
}

// The names in a directory, sorted.
std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(DatasetFolder, RoundTripOfEveryFileIsExact) {
  ScratchDir dir;
  for (CameraModel model : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
    const Dataset d = SmallDataset(model);
    ASSERT_TRUE(WriteDataset(dir.File("ds"), d).ok());
    EXPECT_EQ(Listing(dir.File("ds")),
              std::vector<std::string>({"dataset.yaml", "groundtruth.csv", "groundtruth.tum", "imu.csv",
                                        "landmarks.csv", "observations.csv", "obslam-output.txt",
                                        "position_fixes.csv"}));
    const StatusOr<Dataset> read = ReadDataset(dir.File("ds"));
    ASSERT_TRUE(read.ok()) << read.status().message();
    ExpectSameDataset(read.value(), d);
    ASSERT_TRUE(WriteDataset(dir.File("again/"), read.value()).ok());
    for (const char* name :
         {kDatasetConfigFile, kImuFile, kObservationsFile, kGroundTruthFile, kGroundTruthStatesFile,
          kLandmarksFile, kPositionFixesFile}) {
      EXPECT_EQ(ReadText(dir.File("again/") + name), ReadText(dir.File("ds/") + name)) << name;
    }
    fs::remove_all(dir.File("again"));
  }
  Dataset minimal = SmallDataset(CameraModel::kRelativePosition);
  minimal.landmarks.reset();
  minimal.groundtruth.reset();
  minimal.groundtruth_states.reset();
  minimal.position_fixes.clear();
  ASSERT_TRUE(WriteDataset(dir.File("a/b/minimal"), minimal).ok());
  EXPECT_EQ(Listing(dir.File("a/b/minimal")),
            std::vector<std::string>({"dataset.yaml", "imu.csv", "observations.csv", "obslam-output.txt"}));
  ExpectSameDataset(ReadDataset(dir.File("a/b/minimal")).value(), minimal);
}

TEST(DatasetFolder, ReadErrorsNameTheFile) {
  ScratchDir dir;
  const std::string ds = dir.File("ds");
  ASSERT_TRUE(WriteDataset(ds, SmallDataset(CameraModel::kRelativePosition)).ok());
  EXPECT_EQ(ReadDataset(dir.File("nope")).status().message(),
            dir.File("nope") + ": not a directory");

  // An id that landmarks.csv does not list; without landmarks.csv any id goes.
  std::string observations = ReadText(ds + "/observations.csv");
  WriteText(ds + "/observations.csv", observations + "400000000,9,1,2,3\n");
  Status s = ReadDataset(ds).status();
  EXPECT_EQ(s.message().rfind(
                ds + "/observations.csv:22: column 2 (landmark_id): unknown landmark id 9", 0),
            0u)
      << s.message();
  fs::remove(ds + "/landmarks.csv");
  EXPECT_TRUE(ReadDataset(ds).ok());

  const std::string yaml = ReadText(ds + "/dataset.yaml");
  WriteText(ds + "/dataset.yaml",
            Replace(yaml, "model: relative_position", "model: range_bearing_elevation"));
  s = ReadDataset(ds).status();
  EXPECT_EQ(s.message().rfind(ds + "/dataset.yaml:", 0), 0u) << s.message();
  EXPECT_NE(s.message().find("camera.position_noise: unknown key"), std::string::npos)
      << s.message();
  WriteText(ds + "/dataset.yaml", yaml);

  fs::remove(ds + "/imu.csv");
  s = ReadDataset(ds).status();
  EXPECT_EQ(s.message().rfind(ds + "/imu.csv: missing; a dataset folder holds", 0), 0u)
      << s.message();
}

TEST(DatasetFolder, ReportsImuGapsAndUnusedMeasurementsAsWarnings) {
  ScratchDir dir;
  Dataset d = SmallDataset(CameraModel::kRelativePosition);
  d.imu.erase(d.imu.begin() + 20);
  ASSERT_TRUE(WriteDataset(dir.File("ds"), d).ok());
  std::vector<std::string> warnings;
  ASSERT_TRUE(ReadDataset(dir.File("ds"), &warnings).ok());
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0].rfind(
                dir.File("ds/imu.csv") + ":22: gap of 0.01 s since the sample on line 21", 0),
            0u)
      << warnings[0];
  // The IMU log ends at 0.245 s: observations at 0.28 s and later, the fix
  // at 1 s, are not used.
  EXPECT_EQ(warnings[1], dir.File("ds/observations.csv") + ": 6 of 20 observations lie outside the time of " +
                             dir.File("ds/imu.csv") + " and are not used");
  EXPECT_EQ(warnings[2], dir.File("ds/position_fixes.csv") + ": 1 of 2 position fixes lie outside the time of " +
                             dir.File("ds/imu.csv") + " and are not used");
}

TEST(DatasetFolder, WriteReplacesOnlyADatasetFolderItWrote) {
  ScratchDir dir;
  const Dataset d = SmallDataset(CameraModel::kRangeBearingElevation);
  const std::string ds = dir.File("ds");
  ASSERT_TRUE(WriteDataset(ds, d).ok());
  ASSERT_TRUE(WriteDataset(ds, d).ok());  // its own output: replaced
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>({"ds"}));  // no temporary siblings
  WriteText(ds + "/notes.txt", "mine");
  const Status kept = WriteDataset(ds, d);  // a file it did not write: refused
  EXPECT_NE(kept.message().find("notes.txt"), std::string::npos) << kept.message();
  EXPECT_EQ(ReadText(ds + "/notes.txt"), "mine");

  fs::create_directory(dir.File("empty"));
  EXPECT_TRUE(WriteDataset(dir.File("empty"), d).ok());

  // A hand-written dataset.yaml next to a user's logs does not make the folder
  // obslam's (the README tells users to write one).
  fs::create_directory(dir.File("home"));
  WriteText(dir.File("home/dataset.yaml"), "gravity: 9.81\n");
  WriteText(dir.File("home/thesis.tex"), "precious");
  const Status refused = WriteDataset(dir.File("home"), d);
  EXPECT_EQ(refused.message().rfind(dir.File("home") + ": not replacing it: it is not an output folder of "
                                                       "`obslam simulate` (no obslam-output.txt) and holds "
                                                       "dataset.yaml, thesis.tex;",
                                    0),
            0u)
      << refused.message();
  EXPECT_EQ(ReadText(dir.File("home/thesis.tex")), "precious");
  EXPECT_EQ(Listing(dir.File("home")), std::vector<std::string>({"dataset.yaml", "thesis.tex"}));

  WriteText(dir.File("file"), "x");
  EXPECT_EQ(WriteDataset(dir.File("file"), d).message(),
            dir.File("file") + ": exists and is not a directory");
  EXPECT_EQ(ReadText(dir.File("file")), "x");

  // Failed writes leave nothing behind: a name too long for the temporary
  // sibling (NAME_MAX is 255), a parent that is a file.
  const Status too_long = WriteDataset(dir.File(std::string(250, 'n')), d);
  EXPECT_NE(too_long.message().find("File name too long"), std::string::npos) << too_long.message();
  EXPECT_FALSE(WriteDataset(dir.File("ds/imu.csv/x"), d).ok());
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>({"ds", "empty", "file", "home"}));
  EXPECT_TRUE(ReadDataset(ds).ok());
}

}  // namespace
}  // namespace obslam
