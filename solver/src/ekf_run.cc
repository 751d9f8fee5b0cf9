#include "obslam/solver/ekf_run.h"

#include <chrono>
#include <cmath>
#include <map>
#include <unordered_map>

#include "filter_alignment.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/core/units.h"

namespace obslam {

namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Whether any observation is of a landmark the filter estimates (not
// surveyed in landmarks.csv).
bool ObservesEstimatedLandmarks(const Dataset& d) {
  std::unordered_map<int, bool> known;
  if (d.landmarks) {
    for (const LandmarkSpec& l : *d.landmarks) known[l.id] = l.known;
  }
  for (const Observation& o : d.observations) {
    const auto it = known.find(o.landmark_id);
    if (it == known.end() || !it->second) return true;
  }
  return false;
}

bool IsFinite(const ErrorStateEkf& ekf) {
  const NavState& x = ekf.state();
  // The vehicle block is what is written; a nan or inf elsewhere in P
  // reaches the diagonal at the next update.
  const Eigen::MatrixXd& P = ekf.covariance();
  const Eigen::Index nv = ekf.vehicle_dim();
  return x.p_n.allFinite() && x.v_n.allFinite() && x.C_nb.allFinite() && P.diagonal().allFinite() &&
         P.topLeftCorner(nv, nv).allFinite() &&
         ekf.biases().accel.allFinite() && ekf.biases().gyro.allFinite();
}

Eigen::Matrix<double, 9, 9> PriorCovariance(const PriorSpec& prior) {
  Eigen::Matrix<double, 9, 1> d;
  d << Eigen::Vector3d::Constant(prior.position_var), Eigen::Vector3d::Constant(prior.velocity_var),
      Eigen::Vector3d::Constant(prior.attitude_var);
  return d.asDiagonal();
}
Status TruthCoverageError(TimeNs t) {
  return Status::Error("the covariance simulation (variant truth) needs ground truth over the whole IMU log; it "
                       "ends before t = " + std::to_string(ToSeconds(t)) + " s");
}
}  // namespace

std::string EkfResult::EstimatorName() const {
  switch (options.variant) {
    case EkfVariant::kStandard:
      return "ekf";
    case EkfVariant::kFej:
      return "fej_ekf";
    case EkfVariant::kInvariant:
      return "invariant_ekf";
    case EkfVariant::kTruth:
      return "ekf_truth";
  }
  return "ekf";
}

StatusOr<EkfResult> RunEkf(const Dataset& dataset, const EkfOptions& options, const EkfObserver& observer) {
  const auto start = Clock::now();
  const DatasetConfig& c = dataset.config;
  if (dataset.imu.size() < 2) return Status::Error("dataset: imu.csv needs at least 2 samples");
  if (c.camera.model == CameraModel::kPinhole) {
    return Status::Error("dataset.yaml: camera.model: pinhole: the EKF does not update from pixel tracks yet");
  }
  if (!c.prior) {
    return Status::Error("dataset.yaml: the EKF needs the initial state's prior (prior: position_var, velocity_var, "
                         "attitude_var); it has no free-gauge mode");
  }
  std::optional<GroundTruth> truth;
  if (StatusOr<GroundTruth> t = GroundTruth::FromDataset(dataset); t.ok()) truth = std::move(t).value();
  const bool simulate_covariance = options.variant == EkfVariant::kTruth;
  if (simulate_covariance && (!truth || !dataset.landmarks)) {
    return Status::Error("the covariance simulation (variant truth) needs the dataset's ground truth "
                         "(groundtruth.csv or groundtruth.tum) and true landmarks (landmarks.csv)");
  }
  if (options.frozen_geometry_s < 0.0 || (options.frozen_geometry_s > 0.0 && !simulate_covariance)) {
    return Status::Error("frozen geometry needs the covariance simulation (variant truth) and a positive length");
  }

  EkfOptions resolved = options;
  StatusOr<BiasMode> biases = ResolveBiasMode(options.biases, c.imu);
  if (!biases.ok()) return biases.status();
  resolved.biases = biases.value();

  const TimeNs t0 = dataset.imu.front().t_ns;
  if (simulate_covariance && !truth->Covers(t0)) return Status::Error("ground truth does not cover the first IMU sample");
  EkfResult r;
  NavState x0 = simulate_covariance ? truth->At(t0) : c.initial;
  Eigen::Matrix<double, 9, 9> P0 = PriorCovariance(*c.prior);
  std::optional<TimeNs> aligned_until;
  const bool additive = options.variant == EkfVariant::kStandard || options.variant == EkfVariant::kFej;
  const bool align = !simulate_covariance &&
                     (options.alignment == StartAlignment::kOn ||
                      (options.alignment == StartAlignment::kAuto && additive && ObservesEstimatedLandmarks(dataset) &&
                       std::sqrt(c.prior->attitude_var) > kAutoAlignAttitudeSigmaDeg * kDegToRad));
  if (align) {
    std::string why;
    if (const auto aligned = internal::AlignFilterStart(dataset, x0, P0, options.alignment_window_s,
                                                        options.alignment_tilt_sigma_deg * kDegToRad, &why)) {
      x0 = aligned->x0;
      P0 = aligned->P0;
      aligned_until = aligned->window_end;
      r.alignment = EkfResult::Alignment{ToSeconds(aligned->window_end - t0), 0,
                                         std::sqrt(std::max(P0(6, 6), P0(7, 7))) * kRadToDeg};
    } else {
      r.warnings.push_back("the start could not be aligned (" + why + "): the filter starts from the prior");
    }
  }
  ErrorStateEkf ekf(c, resolved, t0, x0, P0);
  if (dataset.landmarks) {
    for (const LandmarkSpec& l : *dataset.landmarks) {
      if (l.known) ekf.SetKnownLandmark(l.id, l.m_n);
      if (simulate_covariance) ekf.SetTrueLandmark(l.id, l.m_n);
    }
  }

  r.options = resolved;
  r.gate = ekf.gate();
  const std::vector<Observation>& obs = dataset.observations;
  std::size_t j = 0;
  for (; j < obs.size() && obs[j].t_ns < t0; ++j) ++r.dropped;
  long frozen_segment = -1;
  // False when the covariance simulation leaves the ground truth.
  auto propagate = [&](const ImuSample& sample, TimeNs until) {
    if (until <= ekf.t()) return true;
    const auto t = Clock::now();
    if (simulate_covariance) {
      if (!truth->Covers(ekf.t()) || !truth->Covers(until)) return false;
      ekf.SetTruthStep(truth->At(ekf.t()), truth->At(until));
    }
    ekf.Propagate(sample, ToSeconds(until - ekf.t()));
    r.propagation_s += Since(t);
    return true;
  };
  std::vector<Observation> epoch;
  FilterDivergenceMonitor divergence(t0);
  std::optional<TimeNs> last_update;
  std::unordered_map<int, TimeNs> last_seen;
  std::map<int, ErrorStateEkf::RetiredLandmark> retired;  // by id
  std::optional<LostFilter> overflowed;  // the estimate stopped being finite
  for (std::size_t k = 0; k < dataset.imu.size(); ++k) {
    const bool last = k + 1 == dataset.imu.size();
    const TimeNs t_end = last ? dataset.imu[k].t_ns : dataset.imu[k + 1].t_ns;
    while (j < obs.size() && (obs[j].t_ns < t_end || (last && obs[j].t_ns == t_end))) {
      if (!propagate(dataset.imu[k], obs[j].t_ns)) return TruthCoverageError(obs[j].t_ns);
      epoch.clear();
      const TimeNs te = obs[j].t_ns;
      for (; j < obs.size() && obs[j].t_ns == te; ++j) epoch.push_back(obs[j]);
      const auto t = Clock::now();
      if (simulate_covariance) {
        ekf.SetTruth(truth->At(te));
        if (options.frozen_geometry_s > 0.0) {
          const long segment = static_cast<long>(std::floor(ToSeconds(te - t0) / options.frozen_geometry_s));
          if (segment != frozen_segment) {
            const TimeNs ts = t0 + FromSeconds(static_cast<double>(segment) * options.frozen_geometry_s);
            ekf.SetFrozenPosition(truth->At(std::max(ts, t0)).p_n);
            frozen_segment = segment;
          }
        }
      }
      // Epochs closer than min_update_interval_s to the last update are
      // propagated through, their observations skipped.
      // The aligned start holds the window's observations already.
      const bool in_start = aligned_until && te <= *aligned_until;
      const bool skip = in_start || (last_update && te - *last_update < FromSeconds(options.min_update_interval_s));
      if (!skip) last_update = te;
      if (in_start) {
        r.alignment->observations += static_cast<int>(epoch.size());
      } else if (skip) {
        r.skipped += static_cast<int>(epoch.size());
      }
      const ErrorStateEkf::EpochStats s = skip ? ErrorStateEkf::EpochStats{} : ekf.Update(epoch);
      if (options.landmark_window_s > 0.0) {
        for (const Observation& o : epoch) last_seen[o.landmark_id] = te;
        const TimeNs window = FromSeconds(options.landmark_window_s);
        for (int l = ekf.num_landmarks() - 1; l >= 0; --l) {
          const auto seen = last_seen.find(ekf.landmark_id(l));
          if (seen != last_seen.end() && te - seen->second > window) {
            const ErrorStateEkf::RetiredLandmark gone = ekf.Marginalize(l);
            retired[gone.id] = gone;
          }
        }
      }
      r.update_s += Since(t);
      r.observations += skip ? 0 : static_cast<int>(epoch.size());
      r.updates += s.updates;
      r.rejected += s.rejected;
      r.initialized += s.initialized;
      r.nis_sum += s.nis_sum;
      if (!simulate_covariance) divergence.AddEpoch(te, s.updates + s.rejected, s.rejected, s.nis_sum);
      if (!IsFinite(ekf)) {
        // The run ends at the last finite epoch: what follows would be
        // written as inf and nan.
        overflowed = LostFilter{ToSeconds(te - t0), "the estimate or its covariance overflowed (is no longer finite); "
                                                    "the run ends at the epoch before"};
        break;
      }
      r.estimate.t_ns.push_back(te);
      r.estimate.states.push_back(ekf.state());
      r.estimate.covariances.push_back(ekf.covariance().topLeftCorner<9, 9>());
      if (ekf.estimates_biases()) {
        r.estimate.biases.push_back(ekf.biases());
        r.estimate.bias_covariances.push_back(ekf.covariance().block<6, 6>(kAccelBias, kAccelBias));
      }
      if (observer) observer(ekf);
    }
    if (overflowed) break;
    if (!last && !propagate(dataset.imu[k], t_end)) return TruthCoverageError(t_end);
  }
  if (!overflowed) r.dropped += static_cast<int>(obs.size() - j);
  if (overflowed && r.estimate.t_ns.empty()) {
    return Status::Error("the EKF's estimate overflowed at its first epoch (t = " + std::to_string(overflowed->at_s) +
                         " s): nothing to write");
  }

  for (int l = 0; l < ekf.num_landmarks(); ++l) {
    const int o = ekf.LandmarkOffset(l);
    retired[ekf.landmark_id(l)] = {ekf.landmark_id(l), ekf.landmark(l), ekf.covariance().block<3, 3>(o, o)};
  }
  for (const auto& [id, l] : retired) {
    r.estimate.landmarks.push_back({id, l.m_n, false});
    r.estimate.landmark_covariances.push_back(l.covariance);
  }
  if (r.alignment) {
    r.warnings.push_back("the start was aligned with the " + std::to_string(r.alignment->observations) +
                         " observations of the first " + std::to_string(r.alignment->window_s) +
                         " s: they are in the start, not updates (--alignment off to update with them)");
  }
  if (r.skipped > 0) {
    r.warnings.push_back(std::to_string(r.skipped) + " observations were skipped (updates at most every " +
                         std::to_string(options.min_update_interval_s) + " s)");
  }
  if (r.dropped > 0) {
    r.warnings.push_back(std::to_string(r.dropped) + " observations outside the IMU log were left out");
  }
  r.lost = divergence.lost();
  if (overflowed) {
    r.warnings.push_back("the run ends at " + std::to_string(overflowed->at_s) + " s: " + overflowed->why);
    if (!r.lost) r.lost = overflowed;
  }
  if (r.lost) r.warnings.push_back("lost at " + std::to_string(r.lost->at_s) + " s: " + r.lost->why);
  r.wall_time_s = Since(start);
  return r;
}

}  // namespace obslam
