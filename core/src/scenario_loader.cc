#include "obslam/core/scenario_loader.h"

#include <cmath>
#include <filesystem>
#include <set>

#include "obslam/core/gaussian_noise.h"
#include "obslam/core/message_text.h"

#include "sensor_yaml.h"
#include "yaml_fields.h"

namespace obslam {

namespace {

using internal::YamlFields;

// Limits that keep every later stage finite and within memory.
constexpr double kMaxDurationS = 1e6;
constexpr std::size_t kMaxLandmarks = 1'000'000;
constexpr std::size_t kMaxNameBytes = 100;

void LoadSegments(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.CheckKeys(node, "trajectory", {"kind", "segments"});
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
    seg.f_n = y.Vector3InRange(y.Required(segments[i], path, "specific_force"), path + ".specific_force",
                               plausible::kSpecificForce);
    total += seg.duration_s;
    if (total > kMaxDurationS) y.Fail(duration, path + ".duration", "total duration above 1e6 s");
    s->trajectory.segments.push_back(seg);
  }
}

// The flight a segments trajectory describes stays within the plausible
// positions and velocities: per segment the nav-frame acceleration
// a = f_n + g_n is constant, so each axis of v(t) is extreme at the segment's
// ends and each axis of p(t) there or at its vertex t = -v_i / a_i.
void CheckSegmentsFlight(const YamlFields& y, const YAML::Node& segments, const Scenario& s) {
  Eigen::Vector3d p = s.initial.p_n;
  Eigen::Vector3d v = s.initial.v_n;
  double start = 0.0;
  for (std::size_t i = 0; i < s.trajectory.segments.size(); ++i) {
    const SpecificForceSegment& seg = s.trajectory.segments[i];
    const Eigen::Vector3d a = seg.f_n + s.gravity_n();
    const std::string path = YamlFields::Index("trajectory.segments", i);
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<double> times = {seg.duration_s};
      if (a[axis] != 0.0 && -v[axis] / a[axis] > 0.0 && -v[axis] / a[axis] < seg.duration_s) {
        times.push_back(-v[axis] / a[axis]);
      }
      for (double t : times) {
        const double position = p[axis] + v[axis] * t + 0.5 * a[axis] * t * t;
        const double velocity = v[axis] + a[axis] * t;
        const char* name[] = {"x", "y", "z"};
        const auto at = [&](const char* quantity) {
          return std::string("the flight reaches ") + quantity + " " + name[axis] + " at t = " +
                 internal::YamlNumber(start + t) + " s: ";
        };
        if (!plausible::kPosition.Contains(position)) {
          y.Fail(segments[i], path, at("position") + plausible::kPosition.Outside(position));
        }
        if (!plausible::kVelocity.Contains(velocity)) {
          y.Fail(segments[i], path, at("velocity") + plausible::kVelocity.Outside(velocity));
        }
      }
    }
    p += v * seg.duration_s + 0.5 * a * seg.duration_s * seg.duration_s;
    v += a * seg.duration_s;
    start += seg.duration_s;
  }
}

void LoadPoseFileTrajectory(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  TrajectorySpec& t = s->trajectory;
  if (t.kind == TrajectorySpec::Kind::kTum) {
    y.CheckKeys(node, "trajectory", {"kind", "file", "start_s", "duration_s"});
    t.pose_file = internal::ResolvePath(s->directory, y.String(y.Required(node, "trajectory", "file"), "trajectory.file"));
  } else {
    y.CheckKeys(node, "trajectory", {"kind", "groundtruth", "imu", "start_s", "duration_s"});
    t.pose_file = internal::ResolvePath(s->directory, y.String(y.Required(node, "trajectory", "groundtruth"),
                                                  "trajectory.groundtruth"));
    if (YamlFields::Has(node, "imu")) {
      t.imu_file = internal::ResolvePath(s->directory, y.String(node["imu"], "trajectory.imu"));
    }
  }
  if (YamlFields::Has(node, "start_s")) t.start_s = y.InRange(node["start_s"], "trajectory.start_s", plausible::kTimeOffset);
  if (YamlFields::Has(node, "duration_s")) {
    t.duration_s = y.Positive(node["duration_s"], "trajectory.duration_s");
    if (t.duration_s > kMaxDurationS) y.Fail(node["duration_s"], "trajectory.duration_s", "above 1e6 s");
  }
}

void LoadTrajectory(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.RequireMap(node, "trajectory");
  const YAML::Node kind = y.Required(node, "trajectory", "kind");
  const std::string name = y.String(kind, "trajectory.kind");
  if (name == "segments") {
    s->trajectory.kind = TrajectorySpec::Kind::kSegments;
    LoadSegments(y, node, s);
  } else if (name == "tum" || name == "euroc") {
    s->trajectory.kind = name == "tum" ? TrajectorySpec::Kind::kTum : TrajectorySpec::Kind::kEuroc;
    LoadPoseFileTrajectory(y, node, s);
  } else {
    y.Fail(kind, "trajectory.kind", "unknown kind " + QuoteForMessage(name) + " (known: segments, tum, euroc)");
  }
}

// landmarks: {random: {count: N, min: [x, y, z], max: [x, y, z], seed: S}}:
// N landmarks uniform in the box, ids 1..N.
void LoadRandomLandmarks(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  y.CheckKeys(node, "landmarks", {"random"});
  const YAML::Node r = y.Required(node, "landmarks", "random");
  y.CheckKeys(r, "landmarks.random", {"count", "min", "max", "seed"});
  const YAML::Node count_node = y.Required(r, "landmarks.random", "count");
  const int count = y.Int(count_node, "landmarks.random.count");
  if (count < 1 || static_cast<std::size_t>(count) > kMaxLandmarks) {
    y.Fail(count_node, "landmarks.random.count", "must lie in [1, 1e6]");
  }
  const Eigen::Vector3d lo =
      y.Vector3InRange(y.Required(r, "landmarks.random", "min"), "landmarks.random.min", plausible::kPosition);
  const Eigen::Vector3d hi =
      y.Vector3InRange(y.Required(r, "landmarks.random", "max"), "landmarks.random.max", plausible::kPosition);
  if (!(hi.array() >= lo.array()).all()) y.Fail(r["max"], "landmarks.random.max", "below min");
  int seed = 1;
  if (YamlFields::Has(r, "seed")) seed = y.Int(r["seed"], "landmarks.random.seed");
  GaussianNoise rng(static_cast<std::uint64_t>(seed));
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d m;
    for (int a = 0; a < 3; ++a) m[a] = lo[a] + (hi[a] - lo[a]) * rng.Uniform();
    s->landmarks.push_back({i + 1, m, false});
  }
}

void LoadLandmarks(const YamlFields& y, const YAML::Node& node, Scenario* s) {
  if (node.IsMap()) {
    LoadRandomLandmarks(y, node, s);
    return;
  }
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
    lm.m_n = y.Vector3InRange(y.Required(node[i], path, "position"), path + ".position", plausible::kPosition);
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

Scenario Load(const YamlFields& y, const YAML::Node& root, const std::string& source,
              const std::string& directory) {
  y.CheckKeys(root, "",
              {"name", "gravity", "initial", "trajectory", "landmarks", "visibility", "imu",
               "camera", "prior", "landmark_prior_var", "bias_prior", "gps"});
  Scenario s;
  s.source = source;
  s.directory = directory;
  s.name = source;
  if (YamlFields::Has(root, "name")) {
    s.name = y.String(root["name"], "name");
    if (s.name.size() > kMaxNameBytes || EscapeForMessage(s.name) != s.name) {
      y.Fail(root["name"], "name", "must be printable text of at most 100 bytes, got " + QuoteForMessage(s.name));
    }
  }
  if (YamlFields::Has(root, "gravity")) s.gravity = y.InRange(root["gravity"], "gravity", plausible::kGravity);
  LoadTrajectory(y, y.Required(root, "", "trajectory"), &s);
  if (s.trajectory.kind == TrajectorySpec::Kind::kSegments) {
    s.initial = internal::ParseInitial(y, y.Required(root, "", "initial"));
    CheckSegmentsFlight(y, root["trajectory"]["segments"], s);
  } else if (YamlFields::Has(root, "initial")) {
    y.Fail(root["initial"], "initial", "not allowed: the initial state comes from the pose file");
  }
  LoadLandmarks(y, y.Required(root, "", "landmarks"), &s);
  if (YamlFields::Has(root, "visibility")) {
    if (s.trajectory.kind != TrajectorySpec::Kind::kSegments) {
      y.Fail(root["visibility"], "visibility", "needs a segments trajectory; use the field of view");
    }
    LoadVisibility(y, root["visibility"], &s);
  }
  s.imu = internal::ParseImu(y, y.Required(root, "", "imu"), /*with_true_biases=*/true);
  s.camera = internal::ParseCamera(y, y.Required(root, "", "camera"), internal::NoiseUse::kSimulation,
                                   directory, /*with_tracks=*/true);
  if (s.visibility && s.camera.model == CameraModel::kPinhole) {
    y.Fail(root["visibility"], "visibility", "not with a pinhole camera: its images say what it sees");
  }
  if (!s.visibility && !s.camera.fov_half_angle_rad && s.camera.model != CameraModel::kPinhole) {
    y.Fail(root["camera"], "camera.fov_half_angle_deg",
           "required when the scenario has no visibility schedule");
  }
  if (YamlFields::Has(root, "prior")) s.prior = internal::ParsePrior(y, root["prior"]);
  if (YamlFields::Has(root, "landmark_prior_var")) {
    s.landmark_prior_var = y.InRange(root["landmark_prior_var"], "landmark_prior_var", plausible::kLandmarkPriorVar);
  }
  if (YamlFields::Has(root, "bias_prior")) s.bias_prior = internal::ParseBiasPrior(y, root["bias_prior"]);
  if (YamlFields::Has(root, "gps")) {
    const YAML::Node& gps = root["gps"];
    y.CheckKeys(gps, "gps", {"rate_hz", "noise"});
    PositionFixSpec spec;
    spec.rate_hz = y.InRange(y.Required(gps, "gps", "rate_hz"), "gps.rate_hz", plausible::kGpsRate);
    spec.noise = y.InRange(y.Required(gps, "gps", "noise"), "gps.noise", plausible::kPositionSigma);
    s.gps = spec;
  }
  return s;
}

}  // namespace

StatusOr<Scenario> LoadScenarioFromString(const std::string& yaml_text, const std::string& source,
                                          const std::string& directory) {
  StatusOr<YAML::Node> root = internal::ParseYaml(yaml_text, source);
  if (!root.ok()) return root.status();
  const YamlFields fields(source);
  try {
    if (!root.value().IsMap()) fields.Fail(root.value(), "", "expected a map of scenario keys");
    return Load(fields, root.value(), source, directory);
  } catch (const internal::YamlFieldError& e) {
    return Status::Error(e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": " + e.what());
  }
}

StatusOr<Scenario> LoadScenarioFile(const std::string& path) {
  StatusOr<std::string> text = internal::ReadTextFile(path);
  if (!text.ok()) return text.status();
  return LoadScenarioFromString(text.value(), path,
                                std::filesystem::path(path).parent_path().string());
}

}  // namespace obslam
