#include "obslam/solver/ekf_run.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include <glog/logging.h>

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
  if (!d.pixel_observations.empty()) return true;  // a track's point is never surveyed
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
// One camera epoch: observations [begin, end) of the dataset's (pixel)
// observations, all at t.
struct EpochRange {
  TimeNs t;
  std::size_t begin, end;
};
template <class Row>
std::vector<EpochRange> EpochsOf(const std::vector<Row>& rows) {
  std::vector<EpochRange> epochs;
  for (std::size_t i = 0; i < rows.size();) {
    const std::size_t begin = i;
    for (; i < rows.size() && rows[i].t_ns == rows[begin].t_ns; ++i) {
    }
    epochs.push_back({rows[begin].t_ns, begin, i});
  }
  return epochs;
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
  const bool pixels = c.camera.model == CameraModel::kPinhole;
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
  std::optional<internal::FilterStart> aligned;
  const bool additive = options.variant == EkfVariant::kStandard || options.variant == EkfVariant::kFej;
  const bool align = !simulate_covariance &&
                     (options.alignment == StartAlignment::kOn ||
                      (options.alignment == StartAlignment::kAuto && additive && ObservesEstimatedLandmarks(dataset) &&
                       std::sqrt(c.prior->attitude_var) > kAutoAlignAttitudeSigmaDeg * kDegToRad));
  if (align) {
    std::string why;
    const std::optional<BiasPriorSpec> bias_prior =
        resolved.biases != BiasMode::kNone ? std::optional(c.bias_prior_or_default()) : std::nullopt;
    aligned = internal::AlignFilterStart(dataset, x0, P0, options.alignment_window_s,
                                         options.alignment_tilt_sigma_deg * kDegToRad, bias_prior, &why);
    if (aligned) {
      x0 = aligned->x0;
      P0 = aligned->P0.topLeftCorner<9, 9>();
      r.alignment = EkfResult::Alignment{ToSeconds(aligned->window_end - t0), 0,
                                         std::sqrt(std::max(P0(6, 6), P0(7, 7))) * kRadToDeg,
                                         aligned->mismatched_tracks, aligned->untriangulated_tracks, 0};
    } else {
      r.warnings.push_back("the start could not be aligned (" + why + "): the filter starts from the prior");
    }
  }
  CHECK(!aligned || aligned->P0.rows() == (aligned->biases ? kBiasedVehicleErrorDim : 9));
  ErrorStateEkf ekf = aligned && aligned->biases
                          ? ErrorStateEkf(c, resolved, t0, x0, *aligned->biases, Matrix15d(aligned->P0))
                          : ErrorStateEkf(c, resolved, t0, x0, P0);
  if (dataset.landmarks) {
    for (const LandmarkSpec& l : *dataset.landmarks) {
      if (l.known) ekf.SetKnownLandmark(l.id, l.m_n);
      if (simulate_covariance) ekf.SetTrueLandmark(l.id, l.m_n);
    }
  }

  r.options = resolved;
  r.gate = ekf.gate();
  r.measurement_dim = ekf.measurement_dim();
  const std::vector<EpochRange> epochs = pixels ? EpochsOf(dataset.pixel_observations) : EpochsOf(dataset.observations);
  const auto landmark_of = [&](std::size_t i) {
    return pixels ? dataset.pixel_observations[i].track_id : dataset.observations[i].landmark_id;
  };
  const double landmark_window_s =
      pixels && options.landmark_window_s == 0.0 ? kPixelTrackWindowS : options.landmark_window_s;
  std::size_t e = 0;
  for (; e < epochs.size() && epochs[e].t < t0; ++e) r.dropped += static_cast<int>(epochs[e].end - epochs[e].begin);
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
  FilterDivergenceMonitor divergence(t0, ekf.measurement_dim());
  std::optional<TimeNs> last_update;
  std::unordered_map<int, TimeNs> last_seen;
  std::map<int, ErrorStateEkf::RetiredLandmark> retired;  // by id
  std::optional<LostFilter> overflowed;  // the estimate stopped being finite
  struct {
    int tracks = 0, pixels = 0;
    void Add(const ErrorStateEkf::DroppedTracks& d) {
      tracks += d.tracks;
      pixels += d.pixels;
    }
  } untriangulated;  // pixel tracks that never entered the state
  for (std::size_t k = 0; k < dataset.imu.size(); ++k) {
    const bool last = k + 1 == dataset.imu.size();
    const TimeNs t_end = last ? dataset.imu[k].t_ns : dataset.imu[k + 1].t_ns;
    while (e < epochs.size() && (epochs[e].t < t_end || (last && epochs[e].t == t_end))) {
      const EpochRange& epoch = epochs[e++];
      const TimeNs te = epoch.t;
      const int epoch_size = static_cast<int>(epoch.end - epoch.begin);
      if (!propagate(dataset.imu[k], te)) return TruthCoverageError(te);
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
      // The aligned start holds the window's observations already, but for
      // the pixels of the tracks it left out, which update nothing either
      // (given to the filter, they made its tilt worse: README).
      const bool in_start = aligned && te <= aligned->window_end;
      const bool skip = in_start || (last_update && te - *last_update < FromSeconds(options.min_update_interval_s));
      if (!skip) last_update = te;
      if (in_start) {
        int in_the_start = epoch_size;
        if (pixels) {
          in_the_start = 0;
          for (std::size_t i = epoch.begin; i < epoch.end; ++i) {
            in_the_start += aligned->start_tracks.count(dataset.pixel_observations[i].track_id) > 0 ? 1 : 0;
          }
        }
        r.alignment->observations += in_the_start;
        r.alignment->left_out += epoch_size - in_the_start;
      } else if (skip) {
        r.skipped += epoch_size;
      }
      ErrorStateEkf::EpochStats s;
      if (!skip && pixels) {
        s = ekf.UpdatePixels({dataset.pixel_observations.begin() + static_cast<std::ptrdiff_t>(epoch.begin),
                              dataset.pixel_observations.begin() + static_cast<std::ptrdiff_t>(epoch.end)});
      } else if (!skip) {
        s = ekf.Update({dataset.observations.begin() + static_cast<std::ptrdiff_t>(epoch.begin),
                        dataset.observations.begin() + static_cast<std::ptrdiff_t>(epoch.end)});
      }
      if (landmark_window_s > 0.0) {
        for (std::size_t i = epoch.begin; i < epoch.end; ++i) last_seen[landmark_of(i)] = te;
        const TimeNs window = FromSeconds(landmark_window_s);
        std::vector<int> out_of_view;
        for (int l = 0; l < ekf.num_landmarks(); ++l) {
          const auto seen = last_seen.find(ekf.landmark_id(l));
          if (seen != last_seen.end() && te - seen->second > window) out_of_view.push_back(l);
        }
        for (const ErrorStateEkf::RetiredLandmark& gone : ekf.Marginalize(out_of_view)) retired[gone.id] = gone;
        if (pixels) untriangulated.Add(ekf.DropWaitingTracks(te - window));
      }
      r.update_s += Since(t);
      r.observations += skip ? 0 : epoch_size;
      r.updates += s.updates;
      r.rejected += s.rejected;
      r.initialized += s.initialized;
      r.waiting += s.waiting;
      r.tracks_tested += s.tracks_tested;
      r.tracks_rejected += s.tracks_rejected;
      r.nis_sum += s.nis_sum;
      if (!simulate_covariance) {
        // A pixel track's initialisation passes a gate of its own; the tracks
        // that fail it are outliers of the frontend (up to a tenth of the
        // tracks, all of the first tests while far tracks wait), not a sign
        // of a lost filter, whose in-state updates fail.
        // The tracks themselves are judged apart (filter_divergence.h).
        FilterDivergenceMonitor::EpochCounts counts;
        counts.unscored = pixels ? s.initialized : 0;
        counts.rejected = s.rejected - s.rejected_track_pixels;
        counts.observations = s.updates + counts.rejected + counts.unscored;
        counts.nis_sum = s.nis_sum;
        counts.tracks_tested = s.tracks_tested;
        counts.tracks_rejected = s.tracks_rejected;
        divergence.AddEpoch(te, counts);
      }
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
  if (!overflowed) {
    for (; e < epochs.size(); ++e) r.dropped += static_cast<int>(epochs[e].end - epochs[e].begin);
  }
  if (pixels) {
    untriangulated.Add(ekf.DropWaitingTracks(std::numeric_limits<TimeNs>::max()));
    r.untriangulated_tracks = untriangulated.tracks;
    r.untriangulated_pixels = untriangulated.pixels;
  }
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
    if (r.alignment->left_out > 0) {
      r.warnings.push_back(std::to_string(r.alignment->left_out) +
                           " pixels of the alignment's window are in neither the start nor an update: those of the " +
                           std::to_string(r.alignment->untriangulated_tracks) +
                           " tracks that do not triangulate in it (one view, or too little parallax there) and of the " +
                           std::to_string(r.alignment->mismatched_tracks) +
                           " mismatched tracks");
    }
    if (r.alignment->mismatched_tracks > 0) {
      r.warnings.push_back("the start's alignment left out " + std::to_string(r.alignment->mismatched_tracks) +
                           " pixel tracks of its window as mismatches (chi-square above its 99.9% point)");
    }
    if (r.alignment->tilt_sigma_deg > options.alignment_tilt_sigma_deg) {
      r.warnings.push_back("the aligned start's tilt sigma, " + std::to_string(r.alignment->tilt_sigma_deg) +
                           " deg, is above the alignment's target of " +
                           std::to_string(options.alignment_tilt_sigma_deg) +
                           " deg (the window did not determine the tilt better; with biases estimated, their "
                           "prior counts)");
    }
  }
  if (r.skipped > 0) {
    r.warnings.push_back(std::to_string(r.skipped) + " observations were skipped (updates at most every " +
                         std::to_string(options.min_update_interval_s) + " s)");
  }
  if (r.tracks_rejected > 0) {
    r.warnings.push_back(std::to_string(r.tracks_rejected) + " of the " + std::to_string(r.tracks_tested) +
                         " pixel tracks tested at their initialisation failed its gate (mismatches) and were left "
                         "out");
  }
  if (r.untriangulated_tracks > 0) {
    r.warnings.push_back(std::to_string(r.untriangulated_tracks) + " pixel tracks (" +
                         std::to_string(r.untriangulated_pixels) +
                         " pixels) never triangulated (too little parallax, or points behind a camera) and were "
                         "left out");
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
