#ifndef OBSLAM_CORE_SIMULATION_H_
#define OBSLAM_CORE_SIMULATION_H_

// A dataset simulated from a scenario, as `obslam simulate` writes it:
//   - IMU samples along the true trajectory (imu_simulator.h) at imu.rate_hz;
//   - landmark observations at the camera epochs (observation_schedule.h,
//     camera_simulator.h), or a pinhole camera's pixel tracks
//     (pixel_track_simulator.h);
//   - GPS-like position fixes when the scenario has `gps`;
//   - ground truth at every IMU sample (pose, velocity, true biases) and the
//     true landmarks;
//   - dataset.yaml: the scenario's gravity, IMU and camera noise, prior and
//     landmark prior, and the initial state *estimate*: the truth minus an
//     error drawn from the prior, dx ~ N(0, P0) (p_hat = p - dp,
//     v_hat = v - dv, C_hat = Exp(psi) C), or the truth itself when the scenario
//     has no prior or exact_initial is set.
// The random streams (IMU, camera, initial error, position fixes) are derived from one
// seed, so a seed reproduces the dataset bit for bit. The size of the output
// is estimated before any sample is drawn (EstimateDatasetSize), so that a
// predictably huge dataset is refused or warned about before the work.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/core/scenario.h"
#include "obslam/core/stamped_pose.h"
#include "obslam/core/status.h"

namespace obslam {

// The size of the dataset folder a simulation writes, known before any
// sample is drawn: rows from the duration, the rates and the observation
// schedule; bytes per row as the writers write full-precision numbers
// (kBytesPer*), memory as the samples and the largest file's text take it.
struct DatasetSizeEstimate {
  double duration_s = 0.0;
  double imu_rate_hz = 0.0;
  std::uint64_t imu_rows = 0;  // each with a ground-truth row in 2 files
  std::uint64_t observation_rows = 0;
  std::uint64_t fix_rows = 0;
  std::uint64_t total_bytes = 0;
  std::uint64_t largest_file_bytes = 0;
  std::string largest_file;
  std::uint64_t memory_bytes = 0;

  // "about 5.1 GB: 10000001 IMU samples (10000 Hz over 1000 s), each with
  // ground truth in groundtruth.tum and groundtruth.csv, 25001 observations".
  std::string Describe() const;
};
inline constexpr std::uint64_t kBytesPerImuRow = 140;
inline constexpr std::uint64_t kBytesPerTumRow = 130;
inline constexpr std::uint64_t kBytesPerGroundTruthRow = 240;
inline constexpr std::uint64_t kBytesPerObservationRow = 80;
inline constexpr std::uint64_t kBytesPerFixRow = 80;
// In memory per IMU sample: the sample, its true biases, the ground-truth
// pose and two copies of the ground-truth state.
inline constexpr std::uint64_t kMemoryPerImuRow = 440;

// Above this a simulation warns before it starts.
inline constexpr std::uint64_t kLargeDatasetBytes = std::uint64_t{1} << 30;

DatasetSizeEstimate EstimateDatasetSize(const Scenario& scenario, const Trajectory& trajectory,
                                        const ObservationSchedule& schedule);

// Refuses a dataset obslam could not read back (a file over the CSV readers'
// 2 GiB) or that does not fit in `free_bytes`, with a hint; warns (appended
// to `warnings`) above kLargeDatasetBytes.
Status CheckDatasetSize(const DatasetSizeEstimate& estimate, std::uint64_t free_bytes,
                        std::vector<std::string>* warnings);

struct SimulationOptions {
  std::uint64_t seed = 1;
  bool exact_initial = false;
  // Called with a short description of each stage, for progress output.
  std::function<void(const std::string&)> progress;
  // Called with the size estimate before any sample is drawn; an error stops
  // the simulation.
  std::function<Status(const DatasetSizeEstimate&)> check_size;
};

struct SimulatedDataset {
  Dataset dataset;
  std::vector<GroundTruthState> truth;  // at every IMU sample
  // Pinhole cameras: how many tracks were started, and the outlier tracks'
  // ids (pixel_track_simulator.h).
  int num_tracks = 0;
  std::vector<int> outlier_track_ids;
};

StatusOr<SimulatedDataset> SimulateDataset(const Scenario& scenario, const SimulationOptions& options);

}  // namespace obslam

#endif  // OBSLAM_CORE_SIMULATION_H_
