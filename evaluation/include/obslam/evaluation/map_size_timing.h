#ifndef OBSLAM_EVALUATION_MAP_SIZE_TIMING_H_
#define OBSLAM_EVALUATION_MAP_SIZE_TIMING_H_

// Wall time of the EKF and of the batch smoother (solve and marginal
// covariances) against the size of the map, on one flight: the corridor
// flight of benchmark_flights.h (relative-position camera, each landmark in
// view for ~2 s), with L landmarks spread along it. The EKF's state grows to
// 9 + 3 L and every update costs O((9 + 3 L)^2); the smoother's cost grows
// with the number of observations only.
//
// File (WriteMapSizeCsv): timing_vs_map_size.csv with landmarks, observations,
// ekf_state, ekf [s], batch [s] (medians of up to `repeats` runs).

#include <functional>
#include <string>
#include <vector>

#include "obslam/core/status.h"

namespace obslam::evaluation {

struct MapSizeOptions {
  std::vector<int> landmarks = {2, 5, 10, 20, 50, 100, 200, 500, 1000};
  double duration_s = 60.0;
  double camera_hz = 5.0;
  int repeats = 3;
  double budget_s = 10.0;  // fewer repeats once one size's runs took this long
  int num_threads = 2;
  std::function<void(const std::string&)> progress;
};

struct MapSizePoint {
  int landmarks = 0;
  int observations = 0;
  int ekf_state = 0;
  double ekf_s = 0.0;
  double batch_s = 0.0;
};

StatusOr<std::vector<MapSizePoint>> TimeAgainstMapSize(const MapSizeOptions& options);

Status WriteMapSizeCsv(const std::string& dir, const std::vector<MapSizePoint>& points);

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_MAP_SIZE_TIMING_H_
