#include "obslam/diagnostics/observed_flight.h"

#include <algorithm>
#include <map>
#include <set>

#include "obslam/core/observation_schedule.h"
#include "obslam/core/pwcs_segmentation.h"
#include "obslam/core/segments_trajectory.h"
#include "obslam/core/text_table.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/solver/refine.h"

namespace obslam {

namespace {

bool Pixels(const Dataset& d) { return d.config.camera.model == CameraModel::kPinhole; }

// Every landmark id observed or listed, ascending, and its index. (Pixel
// tracks: the tracks only; landmarks.csv is the simulator's whole map.)
std::map<int, int> LandmarkIndex(const Dataset& d) {
  std::set<int> ids;
  for (const Observation& o : d.observations) ids.insert(o.landmark_id);
  for (const PixelObservation& o : d.pixel_observations) ids.insert(o.track_id);
  if (d.landmarks && !Pixels(d)) {
    for (const LandmarkSpec& lm : *d.landmarks) ids.insert(lm.id);
  }
  std::map<int, int> index;
  for (int id : ids) index.emplace(id, static_cast<int>(index.size()));
  return index;
}

// The truth as the flight, when it covers every epoch and knows every
// observed landmark.
bool FromTruth(const Dataset& d, const std::map<int, int>& index, ObservedFlight* f) {
  StatusOr<GroundTruth> truth = GroundTruth::FromDataset(d);
  if (!truth.ok() || !d.landmarks) return false;
  std::map<int, Eigen::Vector3d> known;
  for (const LandmarkSpec& lm : *d.landmarks) known[lm.id] = lm.m_n;
  for (const auto& [id, l] : index) {
    if (known.count(id) == 0) return false;
  }
  const TimeNs t0 = d.imu.front().t_ns;
  if (!truth.value().Covers(t0)) return false;
  f->first = {t0, truth.value().At(t0), {}, {}};
  const auto inside = [&](TimeNs t) { return t >= t0 && t <= d.imu.back().t_ns; };
  std::map<TimeNs, StateEpoch> seen;
  for (const Observation& o : d.observations) {
    if (!inside(o.t_ns)) continue;
    if (!truth.value().Covers(o.t_ns)) return false;
    seen[o.t_ns].landmarks.push_back(index.at(o.landmark_id));
  }
  const std::vector<PinholeCamera>& cameras = d.config.camera.pinhole_cameras;
  for (const PixelObservation& o : d.pixel_observations) {
    if (!inside(o.t_ns)) continue;
    if (!truth.value().Covers(o.t_ns)) return false;
    StateEpoch& e = seen[o.t_ns];
    e.landmarks.push_back(index.at(o.track_id));
    e.r_bc.push_back(cameras[static_cast<std::size_t>(o.camera)].r_b());
  }
  for (auto& [t, e] : seen) {
    if (e.r_bc.empty()) std::sort(e.landmarks.begin(), e.landmarks.end());
    e.t_ns = t;
    e.state = truth.value().At(t);
    f->epochs.push_back(std::move(e));
  }
  for (const auto& [id, l] : index) f->landmarks_n.push_back(known.at(id));
  f->source = "the ground truth";
  return true;
}

// The smoother's estimate as the flight. Pixel tracks: the triangulated
// tracks only (`index` is replaced by theirs), with their pixels' cameras.
Status FromEstimate(const Dataset& d, std::map<int, int>* index, const SmootherOptions& smoother,
                    ObservedFlight* f) {
  RefineOptions options;
  options.smoother = smoother;
  options.covariance = false;
  StatusOr<RefineResult> refined = Refine(d, options);
  if (!refined.ok()) return refined.status();
  if (!refined.value().solve.converged) {
    return Status::Error("the smoother did not converge (" + refined.value().solve.termination +
                         "): no estimate to analyse, and no ground truth covering the flight");
  }
  const SmootherProblem& p = *refined.value().problem;
  f->first = {p.keyframe_time(0), p.State(0), {}, {}};
  if (Pixels(d)) {
    index->clear();
    for (int l = 0; l < p.num_landmarks(); ++l) index->emplace(p.landmark_id(l), 0);
    int next = 0;
    for (auto& [id, i] : *index) i = next++;
  }
  f->epochs = ProblemEpochs(p, [&](int l) { return index->at(p.landmark_id(l)); });
  std::map<int, Eigen::Vector3d> estimated;
  for (int l = 0; l < p.num_landmarks(); ++l) estimated[p.landmark_id(l)] = p.Landmark(l);
  std::map<int, Eigen::Vector3d> listed;
  if (d.landmarks) {
    for (const LandmarkSpec& lm : *d.landmarks) listed[lm.id] = lm.m_n;
  }
  for (const auto& [id, l] : *index) {
    const auto e = estimated.find(id);
    const auto m = listed.find(id);
    // (Neither: observed only outside the IMU log, so never seen here; its
    // columns are empty whatever its position.)
    f->landmarks_n.push_back(e != estimated.end() ? e->second
                                                  : (m != listed.end() ? m->second : Eigen::Vector3d::Zero()));
  }
  f->source = "the smoother's estimate (no ground truth covering every epoch and landmark)";
  return Status::Ok();
}

// Change points of the specific force along the flight's states.
void FindSegments(const Dataset& d, const DatasetFlightOptions& options, ObservedFlight* f) {
  std::vector<TimeNs> times = {f->first.t_ns};
  std::vector<Eigen::Matrix3d> C_nb = {f->first.state.C_nb};
  for (const StateEpoch& e : f->epochs) {
    if (e.t_ns <= times.back()) continue;
    times.push_back(e.t_ns);
    C_nb.push_back(e.state.C_nb);
  }
  if (options.segment_s > 0.0) {
    for (TimeNs t = times.front() + FromSeconds(options.segment_s); t < times.back(); t += FromSeconds(options.segment_s)) {
      f->segment_boundaries.push_back(t);
    }
    f->segments_source = "of " + FormatG(options.segment_s, 3) + " s";
    return;
  }
  SegmentationOptions segmentation;
  segmentation.sigma = d.config.imu.accel_noise;
  const std::vector<FoundSegment> found = FindSpecificForceSegments(
      SpecificForceInNav(d.imu, times, C_nb, d.config.biases.value_or(ImuBiases{})), segmentation);
  for (std::size_t i = 1; i < found.size(); ++i) f->segment_boundaries.push_back(found[i].start_ns);
  f->segments_source = "found in the specific force of the IMU log (" + std::to_string(found.size()) + ")";
}

}  // namespace

StatusOr<ObservedFlight> ObservedFlightOfDataset(const Dataset& d, const std::string& name,
                                                 const DatasetFlightOptions& options) {
  if (d.imu.size() < 2) return Status::Error(name + ": imu.csv needs at least 2 samples");
  if (Pixels(d) ? d.pixel_observations.empty() : d.observations.empty()) {
    return Status::Error(name + (Pixels(d) ? ": tracks.csv has no pixels" : ": observations.csv has no observations"));
  }
  ObservedFlight f;
  f.name = name;
  f.camera = ToString(d.config.camera.model);
  f.g_n = d.config.gravity_n();
  std::map<int, int> index = LandmarkIndex(d);
  if (!FromTruth(d, index, &f)) {
    f.epochs.clear();
    f.landmarks_n.clear();
    if (Status s = FromEstimate(d, &index, options.smoother, &f); !s.ok()) return s;
  }
  for (const auto& [id, l] : index) f.landmark_ids.push_back(id);
  if (f.epochs.empty()) return Status::Error(name + ": no observation inside the IMU log");
  FindSegments(d, options, &f);
  return f;
}

StatusOr<ObservedFlight> ObservedFlightOfScenario(const Scenario& scenario) {
  StatusOr<std::unique_ptr<Trajectory>> trajectory_or = MakeTrajectory(scenario);
  if (!trajectory_or.ok()) return trajectory_or.status();
  const Trajectory& trajectory = *trajectory_or.value();
  StatusOr<ObservationSchedule> schedule = BuildObservationSchedule(scenario, trajectory);
  if (!schedule.ok()) return schedule.status();
  ObservedFlight f;
  f.name = scenario.name;
  f.camera = ToString(scenario.camera.model);
  f.source = "the scenario's trajectory";
  f.g_n = trajectory.gravity_n();
  f.first = {trajectory.start_ns(), trajectory.Sample(trajectory.start_ns()).state, {}, {}};
  const bool pixels = scenario.camera.model == CameraModel::kPinhole;
  for (const CameraEpoch& e : schedule.value().epochs) {
    if (e.landmarks.empty()) continue;
    StateEpoch epoch{e.t_ns, trajectory.Sample(e.t_ns).state, {}, {}};
    if (!pixels) {
      epoch.landmarks = e.landmarks;
    } else {
      // Every landmark in view of a camera, a bearing from each camera that sees it.
      for (int l : e.landmarks) {
        const Eigen::Vector3d y_b =
            epoch.state.C_nb.transpose() * (scenario.landmarks[static_cast<std::size_t>(l)].m_n - epoch.state.p_n);
        for (std::size_t c = 0; c < scenario.camera.pinhole_cameras.size(); ++c) {
          if (!InPinholeView(scenario.camera, c, y_b)) continue;
          epoch.landmarks.push_back(l);
          epoch.r_bc.push_back(scenario.camera.pinhole_cameras[c].r_b());
        }
      }
    }
    f.epochs.push_back(std::move(epoch));
  }
  for (const LandmarkSpec& lm : scenario.landmarks) {
    f.landmark_ids.push_back(lm.id);
    f.landmarks_n.push_back(lm.m_n);
  }
  if (const auto* segments = dynamic_cast<const SegmentsTrajectory*>(&trajectory)) {
    for (std::size_t j = 1; j < scenario.trajectory.segments.size(); ++j) {
      f.segment_boundaries.push_back(segments->segment_start_ns(static_cast<int>(j)));
    }
    f.segments_source = "the scenario's segments";
    return f;
  }
  std::vector<SpecificForceSample> samples;
  const TimeNs step = FromSeconds(1.0 / scenario.imu.rate_hz);
  for (TimeNs t = trajectory.start_ns(); t <= trajectory.end_ns(); t += step) {
    samples.push_back({t, trajectory.Sample(t).f_n});
  }
  SegmentationOptions segmentation;
  segmentation.sigma = scenario.imu.accel_noise;
  const std::vector<FoundSegment> found = FindSpecificForceSegments(samples, segmentation);
  for (std::size_t i = 1; i < found.size(); ++i) f.segment_boundaries.push_back(found[i].start_ns);
  f.segments_source = "found in the specific force of the trajectory (" + std::to_string(found.size()) + ")";
  return f;
}

std::vector<StateEpoch> ProblemEpochs(const SmootherProblem& p, const std::function<int(int)>& index) {
  // One slot per keyframe, then one per frame between keyframes.
  const std::size_t K = static_cast<std::size_t>(p.num_keyframes());
  std::vector<StateEpoch> at(K + p.frames().size());
  const std::vector<PinholeCamera>& cameras = p.dataset().config.camera.pinhole_cameras;
  for (std::size_t l = 0; l < p.pixel_rays().size(); ++l) {
    const int i = index(static_cast<int>(l));
    if (i < 0) continue;
    for (const SmootherProblem::PixelRay& ray : p.pixel_rays()[l]) {
      const bool frame = ray.frame >= 0;
      StateEpoch& e = at[frame ? K + static_cast<std::size_t>(ray.frame) : static_cast<std::size_t>(ray.keyframe)];
      if (frame && e.landmarks.empty()) {
        e.t_ns = p.RayTime(ray);
        e.state = p.RayState(ray);
      }
      e.landmarks.push_back(i);
      e.r_bc.push_back(cameras[static_cast<std::size_t>(ray.camera)].r_b());
    }
  }
  for (const SmootherProblem::BodyObservation& o : p.body_observations()) {
    const int i = index(o.landmark);
    if (i < 0) continue;
    const bool frame = o.frame >= 0;
    StateEpoch& e = at[frame ? K + static_cast<std::size_t>(o.frame) : static_cast<std::size_t>(o.keyframe)];
    if (frame && e.landmarks.empty()) {
      e.t_ns = p.frames()[static_cast<std::size_t>(o.frame)].t_ns;
      e.state = p.EpochState(o.keyframe, o.frame);
    }
    e.landmarks.push_back(i);
  }
  std::vector<StateEpoch> epochs;
  for (std::size_t k = 0; k < at.size(); ++k) {
    StateEpoch& e = at[k];
    if (e.landmarks.empty()) continue;
    if (e.r_bc.empty()) {
      std::sort(e.landmarks.begin(), e.landmarks.end());
      e.landmarks.erase(std::unique(e.landmarks.begin(), e.landmarks.end()), e.landmarks.end());
    }
    if (k < K) {
      e.t_ns = p.keyframe_time(static_cast<int>(k));
      e.state = p.State(static_cast<int>(k));
    }
    epochs.push_back(std::move(e));
  }
  std::stable_sort(epochs.begin(), epochs.end(),
                   [](const StateEpoch& a, const StateEpoch& b) { return a.t_ns < b.t_ns; });
  return epochs;
}

}  // namespace obslam
