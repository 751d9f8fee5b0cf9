#include "obslam/core/scenario_loader.h"

#include <cmath>
#include <set>

#include "obslam/core/so3.h"
#include "yaml_fields.h"

namespace obslam {

namespace {

using internal::YamlFields;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
// Limits that keep every later stage finite and within memory.
constexpr double kMaxDurationS = 1e6;
constexpr double kMaxRateHz = 1e4;
constexpr std::size_t kMaxLandmarks = 1'000'000;

void LoadInitial(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.CheckKeys(node, "initial", {"position", "velocity", "attitude_rpy_deg"});
  s->initial.p_n = y.Vector3(y.Required(node, "initial", "position"), "initial.position");
  s->initial.v_n = y.Vector3(y.Required(node, "initial", "velocity"), "initial.velocity");
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  if (YamlFields::Has(node, "attitude_rpy_deg")) {
    rpy_deg = y.Vector3(node["attitude_rpy_deg"], "initial.attitude_rpy_deg");
  }
  s->initial.C_nb = RotationFromRpy(rpy_deg * kDegToRad);
}

void LoadTrajectory(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.CheckKeys(node, "trajectory", {"kind", "segments"});
  const YAML::Node kind = y.Required(node, "trajectory", "kind");
  if (y.String(kind, "trajectory.kind") != "segments") {
    y.Fail(kind, "trajectory.kind", "unknown kind '" + kind.Scalar() + "' (known: segments)");
  }
  s->trajectory.kind = TrajectorySpec::Kind::kSegments;
  const YAML::Node segments = y.Required(node, "trajectory", "segments");
  y.RequireSequence(segments, "trajectory.segments");
  if (segments.size() == 0) y.Fail(segments, "trajectory.segments", "needs at least one segment");
  double total = 0.0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string path = YamlFields::Index("trajectory.segments", i);
    y.CheckKeys(segments[i], path, {"duration", "specific_force"});
    SpecificForceSegment seg;
    const YAML::Node duration = y.Required(segments[i], path, "duration");
    seg.duration_s = y.Positive(duration, path + ".duration");
    if (seg.duration_s < 1e-6) y.Fail(duration, path + ".duration", "shorter than 1 microsecond");
    seg.f_n = y.Vector3(y.Required(segments[i], path, "specific_force"), path + ".specific_force");
    total += seg.duration_s;
    if (total > kMaxDurationS) y.Fail(duration, path + ".duration", "total duration above 1e6 s");
    s->trajectory.segments.push_back(seg);
  }
}

void LoadLandmarks(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.RequireSequence(node, "landmarks");
  if (node.size() > kMaxLandmarks) y.Fail(node, "landmarks", "more than 1e6 landmarks");
  std::set<int> ids;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string path = YamlFields::Index("landmarks", i);
    y.CheckKeys(node[i], path, {"id", "position", "known"});
    LandmarkSpec lm;
    const YAML::Node id = y.Required(node[i], path, "id");
    lm.id = y.Int(id, path + ".id");
    if (lm.id < 0) y.Fail(id, path + ".id", "must not be negative");
    if (!ids.insert(lm.id).second) y.Fail(id, path + ".id", "duplicate landmark id");
    lm.m_n = y.Vector3(y.Required(node[i], path, "position"), path + ".position");
    if (YamlFields::Has(node[i], "known")) lm.known = y.Bool(node[i]["known"], path + ".known");
    s->landmarks.push_back(lm);
  }
}

void LoadVisibility(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.RequireSequence(node, "visibility");
  if (node.size() != s->trajectory.segments.size()) {
    y.Fail(node, "visibility",
           "has " + std::to_string(node.size()) + " entries for " +
               std::to_string(s->trajectory.segments.size()) + " segments");
  }
  std::vector<std::vector<int>> visibility;
  for (std::size_t j = 0; j < node.size(); ++j) {
    const std::string path = YamlFields::Index("visibility", j);
    y.RequireSequence(node[j], path);
    std::vector<int> seen;
    for (std::size_t k = 0; k < node[j].size(); ++k) {
      const int id = y.Int(node[j][k], YamlFields::Index(path, k));
      if (s->LandmarkIndex(id) < 0) {
        y.Fail(node[j][k], YamlFields::Index(path, k),
               "unknown landmark id " + std::to_string(id));
      }
      for (int other : seen) {
        if (other == id) y.Fail(node[j][k], YamlFields::Index(path, k), "id listed twice");
      }
      seen.push_back(id);
    }
    visibility.push_back(std::move(seen));
  }
  s->visibility = std::move(visibility);
}

void LoadImu(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.CheckKeys(node, "imu", {"rate_hz", "accel_noise", "gyro_noise_deg_s"});
  const YAML::Node rate = y.Required(node, "imu", "rate_hz");
  s->imu.rate_hz = y.Positive(rate, "imu.rate_hz");
  if (s->imu.rate_hz > kMaxRateHz) y.Fail(rate, "imu.rate_hz", "above 10 kHz");
  s->imu.accel_noise = y.NonNegative(y.Required(node, "imu", "accel_noise"), "imu.accel_noise");
  s->imu.gyro_noise =
      y.NonNegative(y.Required(node, "imu", "gyro_noise_deg_s"), "imu.gyro_noise_deg_s") *
      kDegToRad;
}

void LoadCamera(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.RequireMap(node, "camera");
  const YAML::Node model = y.Required(node, "camera", "model");
  if (!FromString(y.String(model, "camera.model"), &s->camera.model)) {
    y.Fail(model, "camera.model",
           "unknown model '" + model.Scalar() +
               "' (known: range_bearing_elevation, relative_position)");
  }
  CameraSpec& c = s->camera;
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
}

void LoadPrior(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.CheckKeys(node, "prior", {"position_var", "velocity_var", "attitude_var"});
  PriorSpec p;
  p.position_var = y.Positive(y.Required(node, "prior", "position_var"), "prior.position_var");
  p.velocity_var = y.Positive(y.Required(node, "prior", "velocity_var"), "prior.velocity_var");
  p.attitude_var = y.Positive(y.Required(node, "prior", "attitude_var"), "prior.attitude_var");
  s->prior = p;
}

Scenario Load(const YamlFields& y, const YAML::Node& root, const std::string& source) {
  y.CheckKeys(root, "",
              {"name", "gravity", "initial", "trajectory", "landmarks", "visibility", "imu",
               "camera", "prior", "landmark_prior_var"});
  Scenario s;
  s.source = source;
  s.name = YamlFields::Has(root, "name") ? y.String(root["name"], "name") : source;
  if (YamlFields::Has(root, "gravity")) s.gravity = y.Positive(root["gravity"], "gravity");
  LoadInitial(y, y.Required(root, "", "initial"), &s);
  LoadTrajectory(y, y.Required(root, "", "trajectory"), &s);
  LoadLandmarks(y, y.Required(root, "", "landmarks"), &s);
  if (YamlFields::Has(root, "visibility")) LoadVisibility(y, root["visibility"], &s);
  LoadImu(y, y.Required(root, "", "imu"), &s);
  LoadCamera(y, y.Required(root, "", "camera"), &s);
  if (!s.visibility && !s.camera.fov_half_angle_rad) {
    y.Fail(root["camera"], "camera.fov_half_angle_deg",
           "required when the scenario has no visibility schedule");
  }
  if (YamlFields::Has(root, "prior")) LoadPrior(y, root["prior"], &s);
  if (YamlFields::Has(root, "landmark_prior_var")) {
    s.landmark_prior_var = y.Positive(root["landmark_prior_var"], "landmark_prior_var");
  }
  return s;
}

}  // namespace

StatusOr<Scenario> LoadScenarioFromString(const std::string& yaml_text, const std::string& source) {
  StatusOr<YAML::Node> root = internal::ParseYaml(yaml_text, source);
  if (!root.ok()) return root.status();
  const YamlFields fields(source);
  try {
    if (!root.value().IsMap()) fields.Fail(root.value(), "", "expected a map of scenario keys");
    return Load(fields, root.value(), source);
  } catch (const internal::YamlFieldError& e) {
    return Status::Error(e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": " + e.what());
  }
}

StatusOr<Scenario> LoadScenarioFile(const std::string& path) {
  StatusOr<std::string> text = internal::ReadTextFile(path);
  if (!text.ok()) return text.status();
  return LoadScenarioFromString(text.value(), path);
}

}  // namespace obslam
