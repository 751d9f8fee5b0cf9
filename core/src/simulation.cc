#include "obslam/core/simulation.h"

#include <cstdio>
#include <utility>

#include "csv_reader.h"

#include "obslam/core/camera_simulator.h"
#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/gaussian_noise.h"
#include "obslam/core/imu_simulator.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/core/pixel_track_simulator.h"
#include "obslam/core/plausible_ranges.h"
#include "obslam/core/so3.h"

namespace obslam {

namespace {

// Independent sub-seeds from one seed (SplitMix64 finaliser).
std::uint64_t SubSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

NavState InitialEstimate(const NavState& truth, const PriorSpec& prior, std::uint64_t seed) {
  GaussianNoise noise(seed);
  const Eigen::Vector3d dp = noise.Vector3(std::sqrt(prior.position_var));
  const Eigen::Vector3d dv = noise.Vector3(std::sqrt(prior.velocity_var));
  const Eigen::Vector3d psi = noise.Vector3(std::sqrt(prior.attitude_var));
  NavState estimate;
  estimate.p_n = truth.p_n - dp;
  estimate.v_n = truth.v_n - dv;
  estimate.C_nb = Exp(psi) * truth.C_nb;  // C = Exp(-psi) C_hat
  return estimate;
}

// Fixes at start + k / rate_hz over the trajectory, z = p_n(t) + n.
std::vector<PositionFix> SimulatePositionFixes(const PositionFixSpec& spec, const Trajectory& trajectory,
                                               std::uint64_t seed) {
  GaussianNoise noise(seed);
  const TimeNs period = FromSeconds(1.0 / spec.rate_hz);
  std::vector<PositionFix> fixes;
  for (TimeNs t = trajectory.start_ns(); t <= trajectory.end_ns(); t += period) {
    fixes.push_back({t, trajectory.Sample(t).state.p_n + noise.Vector3(spec.noise), spec.noise});
  }
  return fixes;
}

void Report(const SimulationOptions& options, const std::string& stage) {
  if (options.progress) options.progress(stage);
}

std::string FormatRate(double hz) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g Hz", hz);
  return buf;
}

// The real IMU log over the trajectory's window, with the biases of the EuRoC
// ground truth (the last estimate at or before each sample).
StatusOr<SimulatedImu> RealImu(const Scenario& scenario, const Trajectory& trajectory) {
  StatusOr<std::vector<ImuSample>> log = ReadImuCsv(scenario.trajectory.imu_file);
  if (!log.ok()) return log.status();
  StatusOr<std::vector<GroundTruthState>> gt = ReadEurocGroundTruth(scenario.trajectory.pose_file);
  if (!gt.ok()) return gt.status();
  SimulatedImu imu;
  std::size_t g = 0;
  for (const ImuSample& s : log.value()) {
    if (s.t_ns < trajectory.start_ns() || s.t_ns > trajectory.end_ns()) continue;
    while (g + 1 < gt.value().size() && gt.value()[g + 1].t_ns <= s.t_ns) ++g;
    imu.samples.push_back(s);
    imu.true_biases.push_back(gt.value()[g].biases);
  }
  if (imu.samples.size() < 2) {
    return Status::Error(scenario.trajectory.imu_file + ": fewer than 2 samples in the trajectory's window");
  }
  const double mean_rate = static_cast<double>(imu.samples.size() - 1) /
                           ToSeconds(imu.samples.back().t_ns - imu.samples.front().t_ns);
  if (std::abs(mean_rate - scenario.imu.rate_hz) > 0.01 * scenario.imu.rate_hz) {
    return Status::Error(scenario.source + ": imu.rate_hz: " + FormatRate(scenario.imu.rate_hz) +
                         " but " + scenario.trajectory.imu_file + " runs at " + FormatRate(mean_rate));
  }
  return imu;
}

// "5.1 GB", "31 MB", "520 kB" (decimal units, two digits or more).
std::string Gigabytes(std::uint64_t bytes) {
  const double b = static_cast<double>(bytes);
  char text[32];
  const double scale = b >= 1e9 ? 1e-9 : b >= 1e6 ? 1e-6 : 1e-3;
  const char* unit = b >= 1e9 ? "GB" : b >= 1e6 ? "MB" : "kB";
  std::snprintf(text, sizeof(text), b * scale >= 100.0 ? "%.0f %s" : "%.2g %s", b * scale, unit);
  return text;
}

// The IMU readings a trajectory implies must be plausible (imu.csv would be
// refused when read): poses a nanosecond apart, or in other units, imply
// absurd rates and forces.
Status CheckSimulatedImu(const Scenario& scenario, const std::vector<ImuSample>& samples) {
  const std::string source =
      scenario.trajectory.kind == TrajectorySpec::Kind::kSegments ? scenario.source : scenario.trajectory.pose_file;
  for (const ImuSample& s : samples) {
    for (int i = 0; i < 3; ++i) {
      const bool rate_ok = plausible::kAngularRate.Contains(s.omega_b[i]);
      if (rate_ok && plausible::kSpecificForce.Contains(s.f_b[i])) continue;
      char at[32];
      std::snprintf(at, sizeof(at), "%.9g s", ToSeconds(s.t_ns - samples.front().t_ns));
      return Status::Error(source + ": the trajectory implies an IMU reading at t = " + at + " of which " +
                           (rate_ok ? plausible::kSpecificForce.Outside(s.f_b[i])
                                    : plausible::kAngularRate.Outside(s.omega_b[i])) +
                           "; check the pose file's timestamps and units (or the scenario's rates)");
    }
  }
  return Status::Ok();
}

}  // namespace

std::string DatasetSizeEstimate::Describe() const {
  char rate[64];
  std::snprintf(rate, sizeof(rate), "%g Hz over %g s", imu_rate_hz, duration_s);
  return "about " + Gigabytes(total_bytes) + ": " + std::to_string(imu_rows) + " IMU samples (" + rate +
         "), each with ground truth in groundtruth.tum and groundtruth.csv, " + std::to_string(observation_rows) +
         " observations" + (fix_rows > 0 ? ", " + std::to_string(fix_rows) + " position fixes" : "");
}

DatasetSizeEstimate EstimateDatasetSize(const Scenario& scenario, const Trajectory& trajectory,
                                        const ObservationSchedule& schedule) {
  DatasetSizeEstimate e;
  e.duration_s = ToSeconds(trajectory.end_ns() - trajectory.start_ns());
  e.imu_rate_hz = scenario.imu.rate_hz;
  e.imu_rows = static_cast<std::uint64_t>(e.duration_s * e.imu_rate_hz) + 1;
  // A pinhole camera reports at most its tracks per frame in each camera.
  const bool pinhole = scenario.camera.model == CameraModel::kPinhole;
  e.observation_rows = pinhole ? schedule.epochs.size() * static_cast<std::uint64_t>(scenario.camera.tracks.per_frame) *
                                     scenario.camera.pinhole_cameras.size()
                               : schedule.num_observations;
  if (scenario.gps) e.fix_rows = static_cast<std::uint64_t>(e.duration_s * scenario.gps->rate_hz) + 1;
  const std::pair<const char*, std::uint64_t> files[] = {
      {"imu.csv", e.imu_rows * kBytesPerImuRow},
      {"groundtruth.tum", e.imu_rows * kBytesPerTumRow},
      {"groundtruth.csv", e.imu_rows * kBytesPerGroundTruthRow},
      {pinhole ? "tracks.csv" : "observations.csv", e.observation_rows * kBytesPerObservationRow},
      {"position_fixes.csv", e.fix_rows * kBytesPerFixRow}};
  for (const auto& [name, bytes] : files) {
    e.total_bytes += bytes;
    if (bytes > e.largest_file_bytes) {
      e.largest_file_bytes = bytes;
      e.largest_file = name;
    }
  }
  e.memory_bytes = e.imu_rows * kMemoryPerImuRow + e.largest_file_bytes;
  return e;
}

Status CheckDatasetSize(const DatasetSizeEstimate& e, std::uint64_t free_bytes, std::vector<std::string>* warnings) {
  const std::string hint = "; lower imu.rate_hz or shorten the flight (the segments' durations, or duration_s)";
  if (e.largest_file_bytes > internal::kMaxCsvBytes) {
    return Status::Error("the dataset would be " + e.Describe() + "; " + e.largest_file + " alone about " +
                         Gigabytes(e.largest_file_bytes) + ", more than the " +
                         internal::ByteSizeText(internal::kMaxCsvBytes) + " obslam reads in one file" + hint);
  }
  if (e.total_bytes > free_bytes) {
    return Status::Error("the dataset would be " + e.Describe() + ", but only " + Gigabytes(free_bytes) +
                         " are free where it goes" + hint);
  }
  if (e.total_bytes > kLargeDatasetBytes && warnings != nullptr) {
    warnings->push_back("writing a large dataset, " + e.Describe() + ", with about " + Gigabytes(e.memory_bytes) +
                        " of memory");
  }
  return Status::Ok();
}

StatusOr<SimulatedDataset> SimulateDataset(const Scenario& scenario, const SimulationOptions& options) {
  StatusOr<std::unique_ptr<Trajectory>> trajectory_or = MakeTrajectory(scenario);
  if (!trajectory_or.ok()) return trajectory_or.status();
  const Trajectory& trajectory = *trajectory_or.value();

  Report(options, "observation schedule");
  StatusOr<ObservationSchedule> schedule = BuildObservationSchedule(scenario, trajectory);
  if (!schedule.ok()) return schedule.status();
  if (options.check_size) {
    if (Status s = options.check_size(EstimateDatasetSize(scenario, trajectory, schedule.value())); !s.ok()) return s;
  }

  SimulatedDataset out;
  Dataset& d = out.dataset;
  SimulatedImu imu;
  if (scenario.trajectory.imu_file.empty()) {
    Report(options, "IMU at " + FormatRate(scenario.imu.rate_hz));
    imu = SimulateImu(trajectory, scenario.imu, SubSeed(options.seed, 0));
    if (Status s = CheckSimulatedImu(scenario, imu.samples); !s.ok()) return s;
  } else {
    Report(options, "real IMU log " + scenario.trajectory.imu_file);
    StatusOr<SimulatedImu> real = RealImu(scenario, trajectory);
    if (!real.ok()) return real.status();
    imu = std::move(real).value();
  }
  d.imu = imu.samples;

  if (scenario.camera.model == CameraModel::kPinhole) {
    Report(options, "pixel tracks");
    SimulatedTracks tracks = SimulatePixelTracks(scenario.camera, scenario.landmarks, trajectory,
                                                 schedule.value(), SubSeed(options.seed, 1));
    d.pixel_observations = std::move(tracks.observations);
    out.outlier_track_ids = std::move(tracks.outlier_track_ids);
    out.num_tracks = tracks.num_tracks;
  } else {
    Report(options, std::to_string(schedule.value().num_observations) + " observations");
    d.observations = SimulateObservations(scenario.camera, scenario.landmarks, trajectory,
                                          schedule.value(), SubSeed(options.seed, 1));
  }

  if (scenario.gps) {
    Report(options, "position fixes at " + FormatRate(scenario.gps->rate_hz));
    d.position_fixes = SimulatePositionFixes(*scenario.gps, trajectory, SubSeed(options.seed, 3));
  }

  Report(options, "ground truth");
  std::vector<StampedPose> poses;
  poses.reserve(d.imu.size());
  out.truth.reserve(d.imu.size());
  for (std::size_t k = 0; k < d.imu.size(); ++k) {
    const NavState x = trajectory.Sample(d.imu[k].t_ns).state;
    const Eigen::Quaterniond q(x.C_nb);
    poses.push_back({d.imu[k].t_ns, x.p_n, q});
    out.truth.push_back({d.imu[k].t_ns, x.p_n, q, x.v_n, imu.true_biases[k]});
  }
  d.groundtruth = std::move(poses);
  d.groundtruth_states = out.truth;
  d.landmarks = scenario.landmarks;

  DatasetConfig& c = d.config;
  c.gravity = scenario.gravity;
  c.imu = scenario.imu;
  c.imu.bias = ImuBiases{};  // the true biases are not the estimator's to know.
  c.camera = scenario.camera;
  c.prior = scenario.prior;
  c.landmark_prior_var = scenario.landmark_prior_var;
  c.bias_prior = scenario.bias_prior;
  const NavState x0 = trajectory.Sample(trajectory.start_ns()).state;
  c.initial = scenario.prior && !options.exact_initial
                  ? InitialEstimate(x0, *scenario.prior, SubSeed(options.seed, 2))
                  : x0;
  return out;
}

}  // namespace obslam
