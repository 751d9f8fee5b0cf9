#include "sensor_yaml.h"

#include "obslam/core/so3.h"

namespace obslam::internal {

NavState ParseInitial(const YamlFields& y, const YAML::Node& node) {
  y.CheckKeys(node, "initial", {"position", "velocity", "attitude_rpy_deg"});
  NavState x;
  x.p_n = y.Vector3(y.Required(node, "initial", "position"), "initial.position");
  x.v_n = y.Vector3(y.Required(node, "initial", "velocity"), "initial.velocity");
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  if (YamlFields::Has(node, "attitude_rpy_deg")) {
    rpy_deg = y.Vector3(node["attitude_rpy_deg"], "initial.attitude_rpy_deg");
  }
  x.C_nb = RotationFromRpy(rpy_deg * kDegToRad);
  return x;
}

ImuSpec ParseImu(const YamlFields& y, const YAML::Node& node, bool with_true_biases) {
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
  const YAML::Node rate = y.Required(node, "imu", "rate_hz");
  imu.rate_hz = y.Positive(rate, "imu.rate_hz");
  if (imu.rate_hz > kMaxRateHz) y.Fail(rate, "imu.rate_hz", "above 10 kHz");
  imu.accel_noise = y.NonNegative(y.Required(node, "imu", "accel_noise"), "imu.accel_noise");
  imu.gyro_noise =
      y.NonNegative(y.Required(node, "imu", "gyro_noise_deg_s"), "imu.gyro_noise_deg_s") * kDegToRad;
  if (YamlFields::Has(node, "accel_bias_random_walk")) {
    imu.accel_bias_random_walk =
        y.NonNegative(node["accel_bias_random_walk"], "imu.accel_bias_random_walk");
  }
  if (YamlFields::Has(node, "gyro_bias_random_walk_deg_s")) {
    imu.gyro_bias_random_walk =
        y.NonNegative(node["gyro_bias_random_walk_deg_s"], "imu.gyro_bias_random_walk_deg_s") *
        kDegToRad;
  }
  if (with_true_biases && YamlFields::Has(node, "accel_bias")) {
    imu.bias.accel = y.Vector3(node["accel_bias"], "imu.accel_bias");
  }
  if (with_true_biases && YamlFields::Has(node, "gyro_bias_deg_s")) {
    imu.bias.gyro = y.Vector3(node["gyro_bias_deg_s"], "imu.gyro_bias_deg_s") * kDegToRad;
  }
  return imu;
}

CameraSpec ParseCamera(const YamlFields& y, const YAML::Node& node) {
  y.RequireMap(node, "camera");
  CameraSpec c;
  const YAML::Node model = y.Required(node, "camera", "model");
  if (!FromString(y.String(model, "camera.model"), &c.model)) {
    y.Fail(model, "camera.model",
           "unknown model '" + model.Scalar() +
               "' (known: range_bearing_elevation, relative_position)");
  }
  if (c.model == CameraModel::kRangeBearingElevation) {
    y.CheckKeys(node, "camera",
                {"model", "rate_hz", "fov_half_angle_deg", "mount_axis", "range_noise",
                 "bearing_noise_deg", "elevation_noise_deg"});
    c.range_noise = y.NonNegative(y.Required(node, "camera", "range_noise"), "camera.range_noise");
    c.bearing_noise_rad =
        y.NonNegative(y.Required(node, "camera", "bearing_noise_deg"), "camera.bearing_noise_deg") *
        kDegToRad;
    c.elevation_noise_rad = y.NonNegative(y.Required(node, "camera", "elevation_noise_deg"),
                                          "camera.elevation_noise_deg") *
                            kDegToRad;
  } else {
    y.CheckKeys(node, "camera",
                {"model", "rate_hz", "fov_half_angle_deg", "mount_axis", "position_noise"});
    c.position_noise =
        y.NonNegative(y.Required(node, "camera", "position_noise"), "camera.position_noise");
  }
  const YAML::Node rate = y.Required(node, "camera", "rate_hz");
  c.rate_hz = y.Positive(rate, "camera.rate_hz");
  if (c.rate_hz > kMaxRateHz) y.Fail(rate, "camera.rate_hz", "above 10 kHz");
  if (YamlFields::Has(node, "fov_half_angle_deg")) {
    const YAML::Node fov = node["fov_half_angle_deg"];
    const double deg = y.Positive(fov, "camera.fov_half_angle_deg");
    if (deg > 180.0) y.Fail(fov, "camera.fov_half_angle_deg", "must be at most 180");
    c.fov_half_angle_rad = deg * kDegToRad;
  }
  if (YamlFields::Has(node, "mount_axis")) {
    const Eigen::Vector3d axis = y.Vector3(node["mount_axis"], "camera.mount_axis");
    if (!(axis.norm() > 1e-9)) y.Fail(node["mount_axis"], "camera.mount_axis", "must be nonzero");
    c.mount_axis_b = axis.normalized();
  }
  return c;
}

PriorSpec ParsePrior(const YamlFields& y, const YAML::Node& node) {
  y.CheckKeys(node, "prior", {"position_var", "velocity_var", "attitude_var"});
  PriorSpec p;
  p.position_var = y.Positive(y.Required(node, "prior", "position_var"), "prior.position_var");
  p.velocity_var = y.Positive(y.Required(node, "prior", "velocity_var"), "prior.velocity_var");
  p.attitude_var = y.Positive(y.Required(node, "prior", "attitude_var"), "prior.attitude_var");
  return p;
}

}  // namespace obslam::internal
