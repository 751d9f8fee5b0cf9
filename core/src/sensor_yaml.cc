#include "sensor_yaml.h"

#include <algorithm>
#include <tuple>
#include <utility>
#include <vector>
#include <cstdio>
#include <cstdlib>
#include <cmath>

#include "csv_reader.h"
#include "obslam/core/camera_calibration.h"
#include "obslam/core/dataset_io.h"
#include "pinhole_camera_yaml.h"
#include "obslam/core/message_text.h"
#include "obslam/core/so3.h"

namespace obslam::internal {

namespace {

using namespace plausible;

// A noise value: in `range`; for estimation, at least kMinEstimationNoise.
double Noise(const YamlFields& y, const YAML::Node& node, const std::string& path, const PlausibleRange& range,
             NoiseUse use) {
  const double v = y.InRange(node, path, range);
  if (use == NoiseUse::kEstimation && v < kMinEstimationNoise) {
    y.Fail(node, path,
           "must be positive for estimation, got " + YamlNumber(v) +
               " (refine, ekf and gauge weight measurements by 1 / noise; 0 means exact simulated data, "
               "for simulate only)");
  }
  return v;
}

}  // namespace

NavState ParseInitial(const YamlFields& y, const YAML::Node& node) {
  y.CheckKeys(node, "initial", {"position", "velocity", "attitude_rpy_deg"});
  NavState x;
  x.p_n = y.Vector3InRange(y.Required(node, "initial", "position"), "initial.position", kPosition);
  x.v_n = y.Vector3InRange(y.Required(node, "initial", "velocity"), "initial.velocity", kVelocity);
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  if (YamlFields::Has(node, "attitude_rpy_deg")) {
    rpy_deg = y.Vector3InRange(node["attitude_rpy_deg"], "initial.attitude_rpy_deg", kAttitudeDeg);
  }
  x.C_nb = RotationFromRpy(rpy_deg * kDegToRad);
  return x;
}

ImuSpec ParseImu(const YamlFields& y, const YAML::Node& node, bool with_true_biases, NoiseUse use) {
  if (with_true_biases) {
    y.CheckKeys(node, "imu",
                {"rate_hz", "accel_noise", "gyro_noise_deg_s", "accel_bias_random_walk",
                 "gyro_bias_random_walk_deg_s", "accel_bias", "gyro_bias_deg_s"});
  } else {
    y.CheckKeys(node, "imu",
                {"rate_hz", "accel_noise", "gyro_noise_deg_s", "accel_bias_random_walk",
                 "gyro_bias_random_walk_deg_s"});
  }
  ImuSpec imu;
  imu.rate_hz = y.InRange(y.Required(node, "imu", "rate_hz"), "imu.rate_hz", kImuRate);
  imu.accel_noise = Noise(y, y.Required(node, "imu", "accel_noise"), "imu.accel_noise", kAccelNoise, use);
  imu.gyro_noise =
      Noise(y, y.Required(node, "imu", "gyro_noise_deg_s"), "imu.gyro_noise_deg_s", kGyroNoiseDeg, use) * kDegToRad;
  if (YamlFields::Has(node, "accel_bias_random_walk")) {
    imu.accel_bias_random_walk =
        y.InRange(node["accel_bias_random_walk"], "imu.accel_bias_random_walk", kAccelRandomWalk);
  }
  if (YamlFields::Has(node, "gyro_bias_random_walk_deg_s")) {
    imu.gyro_bias_random_walk =
        y.InRange(node["gyro_bias_random_walk_deg_s"], "imu.gyro_bias_random_walk_deg_s", kGyroRandomWalkDeg) *
        kDegToRad;
  }
  if (with_true_biases && YamlFields::Has(node, "accel_bias")) {
    imu.bias.accel = y.Vector3InRange(node["accel_bias"], "imu.accel_bias", kAccelBias);
  }
  if (with_true_biases && YamlFields::Has(node, "gyro_bias_deg_s")) {
    imu.bias.gyro = y.Vector3InRange(node["gyro_bias_deg_s"], "imu.gyro_bias_deg_s", kGyroBiasDeg) * kDegToRad;
  }
  return imu;
}

namespace {

// One pinhole camera of camera.cameras: a reference to a calibration file or
// an inline calibration.
PinholeCamera ParseCameraEntry(const YamlFields& y, const YAML::Node& entry, const std::string& path,
                               const std::string& directory) {
  y.RequireMap(entry, path);
  const bool euroc = YamlFields::Has(entry, "sensor_yaml");
  const bool kalibr = YamlFields::Has(entry, "kalibr_yaml");
  if (!euroc && !kalibr) return ParsePinholeCamera(y, entry, path, CalibrationFormat::kInline);
  if (euroc) {
    y.CheckKeys(entry, path, {"sensor_yaml"});
  } else {
    y.CheckKeys(entry, path, {"kalibr_yaml", "cam"});
  }
  const char* key = euroc ? "sensor_yaml" : "kalibr_yaml";
  const std::string key_path = YamlFields::Join(path, key);
  const std::string file = ResolvePath(directory, y.String(entry[key], key_path));
  StatusOr<PinholeCamera> camera =
      euroc ? ReadEurocCameraYaml(file)
            : ReadKalibrCamera(file, y.String(y.Required(entry, path, "cam"), YamlFields::Join(path, "cam")));
  if (!camera.ok()) y.Fail(entry[key], key_path, camera.status().message());
  return camera.value();
}

std::vector<PinholeCamera> ParsePinholeCameras(const YamlFields& y, const YAML::Node& node,
                                               const std::string& directory) {
  y.RequireSequence(node, "camera.cameras");
  if (node.size() < 1 || node.size() > 2) {
    y.Fail(node, "camera.cameras", "expected one camera (monocular) or two (stereo), got " +
                                       std::to_string(node.size()));
  }
  std::vector<PinholeCamera> cameras;
  for (std::size_t i = 0; i < node.size(); ++i) {
    cameras.push_back(ParseCameraEntry(y, node[i], YamlFields::Index("camera.cameras", i), directory));
  }
  return cameras;
}

// A pair [low, high] with low <= high, each in `range`.
std::pair<double, double> Interval(const YamlFields& y, const YAML::Node& node, const std::string& path,
                                   const PlausibleRange& range) {
  if (!node.IsSequence() || node.size() != 2) y.Fail(node, path, "expected [low, high]");
  const double low = y.InRange(node[0], YamlFields::Index(path, 0), range);
  const double high = y.InRange(node[1], YamlFields::Index(path, 1), range);
  if (low > high) y.Fail(node, path, "low must not exceed high");
  return {low, high};
}

PixelTrackSpec ParseTracks(const YamlFields& y, const YAML::Node& node) {
  y.CheckKeys(node, "camera.tracks", {"per_frame", "length_s", "outlier_fraction", "range"});
  PixelTrackSpec t;
  if (YamlFields::Has(node, "per_frame")) {
    const YAML::Node n = node["per_frame"];
    t.per_frame = y.Int(n, "camera.tracks.per_frame");
    if (t.per_frame < 1 || t.per_frame > kMaxTracksPerFrame) {
      y.Fail(n, "camera.tracks.per_frame", "must be in [1, " + std::to_string(kMaxTracksPerFrame) + "]");
    }
  }
  if (YamlFields::Has(node, "length_s")) {
    std::tie(t.min_length_s, t.max_length_s) = Interval(y, node["length_s"], "camera.tracks.length_s", kTrackLength);
  }
  if (YamlFields::Has(node, "outlier_fraction")) {
    t.outlier_fraction = y.InRange(node["outlier_fraction"], "camera.tracks.outlier_fraction", kOutlierFraction);
  }
  if (YamlFields::Has(node, "range")) {
    std::tie(t.min_range, t.max_range) = Interval(y, node["range"], "camera.tracks.range", kViewRange);
  }
  return t;
}

}  // namespace

CameraSpec ParseCamera(const YamlFields& y, const YAML::Node& node, NoiseUse use, const std::string& directory,
                       bool with_tracks) {
  y.RequireMap(node, "camera");
  CameraSpec c;
  const YAML::Node model = y.Required(node, "camera", "model");
  if (!FromString(y.String(model, "camera.model"), &c.model)) {
    y.Fail(model, "camera.model",
           "unknown model " + QuoteForMessage(model.Scalar()) +
               " (known: range_bearing_elevation, relative_position, pinhole)");
  }
  if (c.model == CameraModel::kPinhole) {
    if (with_tracks) {
      y.CheckKeys(node, "camera", {"model", "rate_hz", "pixel_noise", "cameras", "tracks"});
    } else {
      y.CheckKeys(node, "camera", {"model", "rate_hz", "pixel_noise", "cameras"});
    }
    c.pixel_noise = Noise(y, y.Required(node, "camera", "pixel_noise"), "camera.pixel_noise", kPixelNoise, use);
    c.pinhole_cameras = ParsePinholeCameras(y, y.Required(node, "camera", "cameras"), directory);
    if (YamlFields::Has(node, "tracks")) c.tracks = ParseTracks(y, node["tracks"]);
  } else if (c.model == CameraModel::kRangeBearingElevation) {
    y.CheckKeys(node, "camera",
                {"model", "rate_hz", "fov_half_angle_deg", "mount_axis", "range_noise",
                 "bearing_noise_deg", "elevation_noise_deg"});
    c.range_noise = Noise(y, y.Required(node, "camera", "range_noise"), "camera.range_noise", kDistanceNoise, use);
    c.bearing_noise_rad =
        Noise(y, y.Required(node, "camera", "bearing_noise_deg"), "camera.bearing_noise_deg", kAngleNoiseDeg, use) *
        kDegToRad;
    c.elevation_noise_rad = Noise(y, y.Required(node, "camera", "elevation_noise_deg"),
                                  "camera.elevation_noise_deg", kAngleNoiseDeg, use) *
                            kDegToRad;
  } else {
    y.CheckKeys(node, "camera",
                {"model", "rate_hz", "fov_half_angle_deg", "mount_axis", "position_noise"});
    c.position_noise =
        Noise(y, y.Required(node, "camera", "position_noise"), "camera.position_noise", kDistanceNoise, use);
  }
  c.rate_hz = y.InRange(y.Required(node, "camera", "rate_hz"), "camera.rate_hz", kCameraRate);
  if (YamlFields::Has(node, "fov_half_angle_deg")) {
    const YAML::Node fov = node["fov_half_angle_deg"];
    const double deg = y.Positive(fov, "camera.fov_half_angle_deg");
    if (deg > 180.0) y.Fail(fov, "camera.fov_half_angle_deg", "must be at most 180");
    c.fov_half_angle_rad = deg * kDegToRad;
  }
  if (YamlFields::Has(node, "mount_axis")) {
    const Eigen::Vector3d axis = y.Vector3InRange(node["mount_axis"], "camera.mount_axis", kMountAxis);
    if (!(axis.norm() > 1e-9)) y.Fail(node["mount_axis"], "camera.mount_axis", "must be nonzero");
    c.mount_axis_b = axis.normalized();
  }
  return c;
}

PriorSpec ParsePrior(const YamlFields& y, const YAML::Node& node) {
  y.CheckKeys(node, "prior", {"position_var", "velocity_var", "attitude_var"});
  PriorSpec p;
  p.position_var = y.InRange(y.Required(node, "prior", "position_var"), "prior.position_var", kPositionVar);
  p.velocity_var = y.InRange(y.Required(node, "prior", "velocity_var"), "prior.velocity_var", kVelocityVar);
  p.attitude_var = y.InRange(y.Required(node, "prior", "attitude_var"), "prior.attitude_var", kAttitudeVar);
  return p;
}

BiasPriorSpec ParseBiasPrior(const YamlFields& y, const YAML::Node& node) {
  y.CheckKeys(node, "bias_prior", {"accel_var", "gyro_var"});
  BiasPriorSpec p;
  if (YamlFields::Has(node, "accel_var")) {
    p.accel_var = y.InRange(node["accel_var"], "bias_prior.accel_var", kAccelBiasVar);
  }
  if (YamlFields::Has(node, "gyro_var")) p.gyro_var = y.InRange(node["gyro_var"], "bias_prior.gyro_var", kGyroBiasVar);
  return p;
}

namespace {

// Rounds through text and radians usually settle in one step; a value that
// has not settled after this many is written as it stands.
constexpr int kMaxFixedPointSteps = 8;

// The degrees d whose text the emitters write for `radians`: d is a fixed
// point of d -> (d * kDegToRad) / kDegToRad, which is what reading the text
// (d * kDegToRad) and emitting again computes.
double FixedPointDegrees(double radians) {
  double deg = radians / kDegToRad;
  for (int step = 0; step < kMaxFixedPointSteps; ++step) {
    const double again = (deg * kDegToRad) / kDegToRad;
    if (again == deg) break;
    deg = again;
  }
  return deg;
}

// Roll, pitch, yaw [deg] of C_nb on a decimal grid, so that reading the text
// (RotationFromRpy(rpy_deg * kDegToRad)) and emitting again lands on the same
// grid point: the round trip through a rotation matrix moves the angles by
// rounding noise (at most about 3e-14 deg / cos(pitch)), several times less
// than half the grid spacing. Roll and yaw lose conditioning as 1 / cos(pitch)
// towards gimbal lock, so their grid coarsens there.
constexpr int kRpyDecimals = 12;        // 1e-12 deg = 1.7e-14 rad
constexpr int kMinRpyDecimals = 6;      // reached within 2e-4 deg of +-90 pitch
constexpr double kRpyNoiseDeg = 3e-13;  // 10 x the rounding noise at level attitude

double RoundToDecimals(double value, double decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale + 0.0;  // + 0.0: no "-0"
}

Eigen::Vector3d GridRpyDegrees(const Eigen::Matrix3d& C_nb) {
  const Eigen::Vector3d deg = RpyFromRotation(C_nb) / kDegToRad;
  const double pitch = RoundToDecimals(deg.y(), kRpyDecimals);
  const double decimals =
      std::clamp(std::floor(-std::log10(kRpyNoiseDeg / std::cos(pitch * kDegToRad))),
                 double{kMinRpyDecimals}, double{kRpyDecimals});
  return {RoundToDecimals(deg.x(), decimals), pitch, RoundToDecimals(deg.z(), decimals)};
}

// The mount axis, which ParseCamera normalises: a unit vector that
// normalising leaves unchanged (its norm evaluates to exactly 1), found by
// stepping its largest component by a few units in the last place.
Eigen::Vector3d StableUnitVector(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d unit = axis.normalized();
  Eigen::Index largest = 0;
  unit.cwiseAbs().maxCoeff(&largest);
  Eigen::Vector3d v = unit;
  for (int step = 1; step <= 2 * kMaxFixedPointSteps && v.normalized() != v; ++step) {
    const double direction = step % 2 == 1 ? HUGE_VAL : -HUGE_VAL;
    v[largest] = unit[largest];
    for (int k = 0; k < (step + 1) / 2; ++k) v[largest] = std::nextafter(v[largest], direction);
  }
  return v.normalized() == v ? v : unit;
}

void Line(const char* key, const std::string& value, const char* comment, std::string* out) {
  out->append("  ").append(key).append(": ").append(value);
  if (comment[0] != '\0') out->append("  # ").append(comment);
  out->push_back('\n');
}

}  // namespace

std::string YamlNumber(double value) { return NumberText(value); }

std::string YamlVector(const Eigen::Vector3d& v) {
  return "[" + NumberText(v.x()) + ", " + NumberText(v.y()) + ", " + NumberText(v.z()) + "]";
}

// The shortest decimal (at most 17 digits) that reads back, times kDegToRad,
// to exactly `radians`, or "" if none does.
std::string ShortestExactDegrees(double radians) {
  const double deg = radians / kDegToRad;
  for (int digits = 1; digits <= 17; ++digits) {
    char text[40];
    std::snprintf(text, sizeof(text), "%.*g", digits, deg);
    if (std::strtod(text, nullptr) * kDegToRad == radians) return text;
  }
  return "";
}

// So that 15 deg is written "15", not "14.999999999999998": the shortest exact
// decimal; when there is none, that of the value the fixed point above reads
// back as, so that writing what was read reproduces the text.
std::string YamlDegrees(double radians) {
  const std::string exact = ShortestExactDegrees(radians);
  if (!exact.empty()) return exact;
  const std::string fixed = NumberText(FixedPointDegrees(radians));
  const std::string again = ShortestExactDegrees(std::strtod(fixed.c_str(), nullptr) * kDegToRad);
  return again.empty() ? fixed : again;
}

std::string YamlDegreesVector(const Eigen::Vector3d& radians) {
  return "[" + YamlDegrees(radians.x()) + ", " + YamlDegrees(radians.y()) + ", " + YamlDegrees(radians.z()) + "]";
}

void EmitInitial(const NavState& x, std::string* out) {
  out->append("initial:\n");
  Line("position", YamlVector(x.p_n), "p_n [m], ENU", out);
  Line("velocity", YamlVector(x.v_n), "v_n [m/s]", out);
  Line("attitude_rpy_deg", YamlVector(GridRpyDegrees(x.C_nb)),
       "[deg], C_nb = Rz(yaw) Ry(pitch) Rx(roll)", out);
}

void EmitImu(const ImuSpec& imu, bool with_true_biases, std::string* out) {
  out->append("imu:\n");
  Line("rate_hz", YamlNumber(imu.rate_hz), "[Hz]", out);
  Line("accel_noise", YamlNumber(imu.accel_noise), "[m/s^2] per sample, 1 sigma", out);
  Line("gyro_noise_deg_s", YamlDegrees(imu.gyro_noise), "[deg/s] per sample, 1 sigma", out);
  Line("accel_bias_random_walk", YamlNumber(imu.accel_bias_random_walk), "[m/s^2/sqrt(s)]", out);
  Line("gyro_bias_random_walk_deg_s", YamlDegrees(imu.gyro_bias_random_walk),
       "[deg/s/sqrt(s)]", out);
  if (with_true_biases) {
    Line("accel_bias", YamlVector(imu.bias.accel), "true initial bias [m/s^2]", out);
    Line("gyro_bias_deg_s", YamlDegreesVector(imu.bias.gyro), "true initial bias [deg/s]", out);
  }
}

void EmitCamera(const CameraSpec& camera, std::string* out) {
  out->append("camera:\n");
  Line("model", ToString(camera.model), "", out);
  Line("rate_hz", YamlNumber(camera.rate_hz), "[Hz]", out);
  if (camera.model == CameraModel::kPinhole) {
    Line("pixel_noise", YamlNumber(camera.pixel_noise), "[px] per axis, 1 sigma", out);
    out->append("  cameras:  # calibrations (EuRoC sensor.yaml); index = tracks.csv's camera column\n");
    for (std::size_t i = 0; i < camera.pinhole_cameras.size(); ++i) {
      out->append("    - {sensor_yaml: " + DatasetCameraFile(static_cast<int>(i)) + "}\n");
    }
    return;
  }
  if (camera.model == CameraModel::kRangeBearingElevation) {
    Line("range_noise", YamlNumber(camera.range_noise), "[m], 1 sigma", out);
    Line("bearing_noise_deg", YamlDegrees(camera.bearing_noise_rad), "[deg], 1 sigma", out);
    Line("elevation_noise_deg", YamlDegrees(camera.elevation_noise_rad), "[deg], 1 sigma", out);
  } else {
    Line("position_noise", YamlNumber(camera.position_noise), "[m] per axis, 1 sigma", out);
  }
  if (camera.fov_half_angle_rad) {
    Line("fov_half_angle_deg", YamlDegrees(*camera.fov_half_angle_rad),
         "[deg], cone about mount_axis", out);
  }
  Line("mount_axis", YamlVector(StableUnitVector(camera.mount_axis_b)), "body frame (FLU)",
       out);
}

void EmitPrior(const PriorSpec& prior, std::string* out) {
  out->append("prior:  # variances of the initial state estimate\n");
  Line("position_var", YamlNumber(prior.position_var), "[m^2]", out);
  Line("velocity_var", YamlNumber(prior.velocity_var), "[(m/s)^2]", out);
  Line("attitude_var", YamlNumber(prior.attitude_var), "[rad^2]", out);
}

void EmitBiasPrior(const BiasPriorSpec& prior, std::string* out) {
  out->append("bias_prior:  # variances of the initial bias estimate, per axis\n");
  Line("accel_var", YamlNumber(prior.accel_var), "[(m/s^2)^2]", out);
  Line("gyro_var", YamlNumber(prior.gyro_var), "[(rad/s)^2]", out);
}

}  // namespace obslam::internal
