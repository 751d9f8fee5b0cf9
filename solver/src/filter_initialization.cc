#include "filter_initialization.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "obslam/solver/ekf_run.h"
#include "obslam/solver/nav_state_block.h"

namespace obslam::internal {

namespace {
constexpr double kLandmarkWindowS = 1.0;
// The forward pass uses at most this many observations per second, in whole
// epochs: dense visual-inertial data (the EuRoC example: 39 per epoch at
// 20 Hz) is updated every ~0.2 s (measured: the pass 2.1 -> 0.6 s, the same 3
// iterations after it), sparse data (the paper's 1.5 per epoch) at every
// epoch (at 5 Hz the invariant EKF with a constant bias loses the paper's
// flight from a 17-degree prior draw).
constexpr double kObservationsPerSecond = 200.0;

double ObservationsPerEpoch(const std::vector<Observation>& observations) {
  std::size_t epochs = 0;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    epochs += i == 0 || observations[i].t_ns != observations[i - 1].t_ns ? 1 : 0;
  }
  return epochs == 0 ? 0.0 : static_cast<double>(observations.size()) / static_cast<double>(epochs);
}
// Observations per epoch up to which the pass relinearises every epoch
// (paper: 1.5). Above it, the default rule: on the dense room flight (46 per
// epoch, 145 s) the two passes take 1.66 s instead of 2.20 s, on EuRoC (39)
// 0.47 s instead of 0.64 s, with the same solve after them (2 and 8
// iterations, the same optimum).
constexpr double kRelinearizeEveryEpochUpTo = 10.0;
// The pass uses every k-th pixel track or landmark (by id; surveyed
// landmarks all), k the smallest for which at most kPassTracksPerEpoch are
// seen per epoch on average, and when that pass is not consistent, every
// k/2-th, ... down to every one.
// The filter's update costs grow with the tracks and pose clones in its
// state, the smoother's start hardly improves with them (EuRoC V1_02 stereo,
// ~100 tracks per epoch: every track 12.1 s and 13 iterations after it,
// every 4th 0.59 s and 11, the same optimum; monocular, every 4th loses
// consistency, every 2nd 1.3 s against 6.3 s); the tracks left out are
// triangulated from the filtered trajectory like the rest. Relative
// positions likewise (the dense room flight, 46 landmarks per epoch, 145 s:
// every landmark 1.3 s, every second 0.3 s, and 2 iterations after either);
// the landmarks left out are placed at their first observation from the
// filtered trajectory.
constexpr double kPassTracksPerEpoch = 25.0;

int TrackStride(const Dataset& d) {
  if (d.config.camera.model != CameraModel::kPinhole) {
    return std::max(1, static_cast<int>(std::ceil(ObservationsPerEpoch(d.observations) / kPassTracksPerEpoch)));
  }
  const std::vector<PixelObservation>& pixels = d.pixel_observations;
  std::size_t epochs = 0, seen = 0;
  std::unordered_set<int> tracks;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (i == 0 || pixels[i].t_ns != pixels[i - 1].t_ns) {
      ++epochs;
      seen += tracks.size();
      tracks.clear();
    }
    tracks.insert(pixels[i].track_id);
  }
  seen += tracks.size();
  if (epochs == 0) return 1;
  const double per_epoch = static_cast<double>(seen) / static_cast<double>(epochs);
  return std::max(1, static_cast<int>(std::ceil(per_epoch / kPassTracksPerEpoch)));
}

// ", one pixel track in k" when stride k > 1.
std::string TracksUsed(const Dataset& d, int stride) {
  if (stride <= 1) return std::string();
  const bool pixels = d.config.camera.model == CameraModel::kPinhole;
  return std::string(pixels ? ", one pixel track in " : ", one landmark in ") + std::to_string(stride);
}

// The dataset without the observations of the problem's frames between
// keyframes (smoother_options.h: keyframe_interval_s): the filter's epochs
// are the keyframes, and it updates at their rate.
Dataset WithKeyframeObservationsOnly(const SmootherProblem& p) {
  Dataset kept = p.dataset();
  // A frame at its keyframe's time has the keyframe's observations (smoother_problem.cc).
  std::vector<TimeNs> frames;
  for (const SmootherProblem::PropagatedFrame& f : p.frames()) {
    if (f.t_ns > p.keyframe_time(f.keyframe)) frames.push_back(f.t_ns);
  }
  const auto at_frame = [&](TimeNs t) {
    const auto it = std::upper_bound(frames.begin(), frames.end(), t);
    return it != frames.begin() && t - *std::prev(it) < SmootherProblem::kSimultaneousNs;
  };
  std::vector<PixelObservation>& pixels = kept.pixel_observations;
  pixels.erase(std::remove_if(pixels.begin(), pixels.end(), [&](const PixelObservation& o) { return at_frame(o.t_ns); }),
               pixels.end());
  std::vector<Observation>& observations = kept.observations;
  observations.erase(
      std::remove_if(observations.begin(), observations.end(), [&](const Observation& o) { return at_frame(o.t_ns); }),
      observations.end());
  return kept;
}

constexpr double kMaxRejectedShare = 0.05;
constexpr double kMaxMeanNis = 10.0;
// The invariant EKF first (the best start of the bias-free flights); with
// bias states on a flight at constant attitude, where the
// tilt/accelerometer-bias pairs are unobservable, it could lose the flight
// from a start at the prior's draw (paper-case-2: 1,248 of 3,750
// observations rejected) where the FEJ EKF kept it (14 rejected), and on
// other draws both lost it while the filters without bias states kept it.
// Since their start is aligned (ConsistentPass), bias_observability's flights
// no longer need the fallbacks; they stay for data the alignment misjudges.
constexpr EkfVariant kVariantsInOrder[] = {EkfVariant::kInvariant, EkfVariant::kFej};

// The forward pass of one EKF variant, when it stays consistent; else why not.
std::optional<EkfResult> ConsistentPass(const Dataset& d, EkfVariant variant, BiasMode biases, bool aligned_start,
                                        int stride, std::string* why) {
  EkfOptions options;
  options.variant = variant;
  options.biases = biases;
  const bool pixels = d.config.camera.model == CameraModel::kPinhole;
  if (!pixels) options.landmark_window_s = kLandmarkWindowS;  // pixel tracks: the filter's own
  const Dataset thinned = stride > 1 ? WithEveryKthTrack(d, stride) : Dataset{};
  const Dataset& used = stride > 1 ? thinned : d;
  const double per_epoch = ObservationsPerEpoch(used.observations);
  options.min_update_interval_s = per_epoch / kObservationsPerSecond;
  // Sparse data relinearises every epoch (ekf_options.h: the better start
  // on the paper's flight); dense data and pixel tracks, whose relinearisations
  // of an epoch of tens to hundreds of observations cost more than they gain,
  // keep the default rule.
  if (!pixels && per_epoch <= kRelinearizeEveryEpochUpTo) options.relinearization_cost = -1.0;
  // With biases estimated by the smoother (aligned_start), the start's tilt
  // aligned with gravity as the first observations show it, the biases at
  // their prior mean (filter_alignment.h). At constant attitude the filter
  // cannot tell tilt from accelerometer bias: from a prior draw 17 degrees
  // off, its updates split the gravity error between them (paper-case-2: a
  // 6 m/s^2 bias against a 0.5 m/s^2 prior), and the smoother then walks back
  // along that valley (bias_observability, seed 2: up to 81 iterations; with
  // the alignment at most 7 but for paper-case-1's yaw-rate bias, 22).
  // Not for pixel tracks: on the EuRoC stereo excerpt from a 17 deg prior
  // the aligned start (filter_alignment.h) led to 26 iterations, the
  // unaligned invariant EKF to 14, and the same optimum.
  if (aligned_start && !pixels) options.alignment = StartAlignment::kOn;
  StatusOr<EkfResult> run = RunEkf(used, options);
  if (!run.ok()) {
    *why = run.status().message();
    return std::nullopt;
  }
  const EkfResult& r = run.value();
  const double mean_nis = r.updates > 0 ? r.nis_sum / r.updates : 0.0;
  if (r.updates == 0 || r.rejected > kMaxRejectedShare * r.observations || mean_nis > kMaxMeanNis) {
    *why = "the " + ToString(variant) + " EKF (biases " + ToString(biases) + TracksUsed(d, stride) +
           ") was not consistent (" + std::to_string(r.rejected) + " of " + std::to_string(r.observations) +
           " observations rejected, mean NIS " + std::to_string(mean_nis) + ")";
    return std::nullopt;
  }
  return std::move(run).value();
}

// The dataset whose initial bias estimate and prior are a pass's last bias
// estimate and its covariance (per group the largest variance), widened by
// the random walk over the pass (q^2 T): the second pass starts from what the
// first learnt of the biases over the whole flight. A weakly observed bias
// otherwise wanders early in the forward pass and takes the attitude along:
// paper-case-1 (hover above its landmark, then a turn-free acceleration),
// seed 2: the invariant EKF's yaw-rate bias reached -0.03 rad/s at sigma
// 0.005 (the truth 0) and its yaw 88 degrees by 48 s; the smoother then took
// 26 iterations from that start, 6 from the second pass's (the same optimum).
Dataset WithBiasesOf(const Dataset& d, const EkfResult& r) {
  Dataset seeded = d;
  const Eigen::Matrix<double, 6, 6>& P = r.estimate.bias_covariances.back();
  const double T = ToSeconds(r.estimate.t_ns.back() - r.estimate.t_ns.front());
  const ImuSpec& imu = d.config.imu;
  seeded.config.biases = r.estimate.biases.back();
  seeded.config.bias_prior = BiasPriorSpec{
      P.diagonal().head<3>().maxCoeff() + imu.accel_bias_random_walk * imu.accel_bias_random_walk * T,
      P.diagonal().tail<3>().maxCoeff() + imu.gyro_bias_random_walk * imu.gyro_bias_random_walk * T};
  return seeded;
}

}  // namespace

Dataset WithEveryKthTrack(const Dataset& d, int stride) {
  std::unordered_set<int> surveyed;
  if (d.landmarks) {
    for (const LandmarkSpec& l : *d.landmarks) {
      if (l.known) surveyed.insert(l.id);
    }
  }
  const auto dropped = [&](int id) { return id % stride != 0 && surveyed.count(id) == 0; };
  Dataset thinned = d;
  std::vector<PixelObservation>& pixels = thinned.pixel_observations;
  pixels.erase(std::remove_if(pixels.begin(), pixels.end(), [&](const PixelObservation& o) { return dropped(o.track_id); }),
               pixels.end());
  std::vector<Observation>& observations = thinned.observations;
  observations.erase(std::remove_if(observations.begin(), observations.end(),
                                    [&](const Observation& o) { return dropped(o.landmark_id); }),
                     observations.end());
  return thinned;
}

bool InitializeFromFilter(SmootherProblem* p, std::string* note, std::vector<std::string>* warnings) {
  const Dataset at_keyframes = p->frames().empty() ? Dataset{} : WithKeyframeObservationsOnly(*p);
  const Dataset& d = p->frames().empty() ? p->dataset() : at_keyframes;
  if (!d.config.prior) {
    *note = "no prior on the first state";
    return false;
  }
  std::optional<EkfResult> pass;
  std::string why;
  int stride = 1;
  const bool pixels = d.config.camera.model == CameraModel::kPinhole;
  // The problem's bias model first, then (when it estimates biases) none:
  // the biases stay at dataset.yaml's estimate for the solve to find.
  std::vector<BiasMode> models = {p->bias_mode()};
  if (p->bias_mode() != BiasMode::kNone) models.push_back(BiasMode::kNone);
  for (BiasMode biases : models) {
    for (EkfVariant variant : kVariantsInOrder) {
      for (stride = TrackStride(d);; stride /= 2) {
        std::string this_why;
        pass = ConsistentPass(d, variant, biases, p->bias_mode() != BiasMode::kNone, stride, &this_why);
        if (pass) break;
        why += (why.empty() ? "" : "; ") + this_why;
        if (stride <= 1) break;
      }
      if (pass) break;
    }
    if (pass) break;
  }
  if (!pass) {
    *note = why;
    return false;
  }
  // With bias states, a second pass seeded with the first's biases, kept
  // when it stays consistent.
  std::string second_pass;
  double pass_s = pass->wall_time_s;
  if (!pass->estimate.biases.empty() && pass->estimate.bias_covariances.size() == pass->estimate.biases.size()) {
    std::string second_why;
    std::optional<EkfResult> second =
        ConsistentPass(WithBiasesOf(d, *pass), pass->options.variant, pass->options.biases.value_or(p->bias_mode()),
                       p->bias_mode() != BiasMode::kNone, stride, &second_why);
    if (second) {
      pass_s += second->wall_time_s;
      pass = std::move(second);
      second_pass = ", a second pass from the first's biases";
    } else {
      second_pass = ", one pass (the second, from its biases: " + second_why + ")";
    }
  }
  const EkfResult& r = *pass;
  const double mean_nis = r.nis_sum / r.updates;
  std::unordered_map<TimeNs, std::size_t> epoch;
  for (std::size_t k = 0; k < r.estimate.t_ns.size(); ++k) epoch[r.estimate.t_ns[k]] = k;
  // The filter's epoch of each keyframe; a keyframe of a position fix alone
  // has none.
  constexpr std::size_t kNoEpoch = static_cast<std::size_t>(-1);
  std::vector<std::size_t> at(static_cast<std::size_t>(p->num_keyframes()), kNoEpoch);
  for (int k = 1; k < p->num_keyframes(); ++k) {
    const auto it = epoch.find(p->keyframe_time(k));
    if (it != epoch.end()) at[static_cast<std::size_t>(k)] = it->second;
  }
  if (p->num_keyframes() < 2 || at[1] == kNoEpoch) {
    *note = "the first keyframe after the start is not a camera epoch (a position fix)";
    return false;
  }
  // Biases: per keyframe as filtered (random walk; x_0's block takes x_1's),
  // or the filter's last estimate, which has seen the whole flight
  // (constant). A keyframe without an epoch is the IMU's prediction from the
  // one before it, with its biases.
  const auto set_biases = [](const ImuBiases& b, double* block) {
    std::copy(b.accel.data(), b.accel.data() + 3, block);
    std::copy(b.gyro.data(), b.gyro.data() + 3, block + 3);
  };
  const bool per_keyframe = !r.estimate.biases.empty() && p->bias_mode() == BiasMode::kRandomWalk;
  if (!r.estimate.biases.empty() && p->bias_mode() == BiasMode::kConstant) {
    set_biases(r.estimate.biases.back(), p->bias_block(0));
  }
  const Eigen::Vector3d g_n = GravityNav(p->gravity());
  for (int k = 1; k < p->num_keyframes(); ++k) {
    const std::size_t e = at[static_cast<std::size_t>(k)];
    if (e == kNoEpoch) {
      if (per_keyframe) std::copy(p->bias_block(k - 1), p->bias_block(k - 1) + 6, p->bias_block(k));
      const NavStateBlock b = ToBlock(p->Preintegration(k - 1).Predict(p->State(k - 1), p->Biases(k - 1), g_n));
      std::copy(b.begin(), b.end(), p->state_block(k));
      continue;
    }
    if (per_keyframe) set_biases(r.estimate.biases[e], p->bias_block(k));
    const NavStateBlock b = ToBlock(r.estimate.states[e]);
    std::copy(b.begin(), b.end(), p->state_block(k));
  }
  if (per_keyframe) std::copy(p->bias_block(1), p->bias_block(1) + 6, p->bias_block(0));
  // The filter does not smooth back to x_0: take it from x_1 through the
  // first IMU factor, inverted exactly, so that the start is consistent with
  // the IMU (else its residual alone is ~1e9 after the filter's corrections).
  const NavStateBlock x0 = ToBlock(p->Preintegration(0).PredictBackward(p->State(1), p->Biases(0), g_n));
  std::copy(x0.begin(), x0.end(), p->state_block(0));
  std::unordered_map<int, Eigen::Vector3d> landmark;
  for (const LandmarkSpec& l : r.estimate.landmarks) landmark[l.id] = l.m_n;
  for (int l = 0; l < p->num_landmarks(); ++l) {
    const auto it = landmark.find(p->landmark_id(l));
    if (p->landmark_known(l)) continue;
    if (it != landmark.end()) {
      std::copy(it->second.data(), it->second.data() + 3, p->landmark_block(l));
    } else if (!pixels) {
      p->ReinitializeLandmark(l);  // left out of the pass: from the filtered trajectory
    }
  }
  if (p->bias_mode() != BiasMode::kNone && !r.alignment && d.config.camera.model != CameraModel::kPinhole) {
    warnings->push_back("the filter initialisation could not align its start with gravity; from the prior, at "
                        "constant attitude the solve may walk far along the tilt/accelerometer-bias pairs");
  }
  *note = "initialised by the " + ToString(r.options.variant) + " EKF (biases " +
          ToString(r.options.biases.value_or(BiasMode::kNone)) + TracksUsed(d, stride) + second_pass + ", mean NIS " +
          std::to_string(mean_nis) + ", " + std::to_string(pass_s) + " s)";
  return true;
}

}  // namespace obslam::internal
