#include "obslam/evaluation/map_size_timing.h"

#include <sstream>

#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/core/file_io.h"
#include "obslam/core/simulation.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/refine.h"

namespace obslam::evaluation {

StatusOr<std::vector<MapSizePoint>> TimeAgainstMapSize(const MapSizeOptions& options) {
  std::vector<MapSizePoint> points;
  for (int L : options.landmarks) {
    if (L < 1) return Status::Error("map size: landmark counts must be positive");
    const Scenario s = CorridorFlight(options.duration_s, L, options.camera_hz, /*seed=*/7);
    StatusOr<SimulatedDataset> sim = SimulateDataset(s, {});
    if (!sim.ok()) return sim.status();
    const Dataset& d = sim.value().dataset;
    MapSizePoint p;
    p.landmarks = L;
    p.observations = static_cast<int>(d.observations.size());
    Status failure;
    p.ekf_s = MedianSecondsWithin(options.repeats, options.budget_s, [&] {
      StatusOr<EkfResult> r = RunEkf(d, {});
      if (!r.ok()) {
        failure = r.status();
        return;
      }
      p.ekf_state = 9 + 3 * static_cast<int>(r.value().estimate.landmarks.size());
    });
    if (!failure.ok()) return failure;
    RefineOptions refine;
    refine.smoother.progress = false;
    refine.smoother.num_threads = options.num_threads;
    p.batch_s = MedianSecondsWithin(options.repeats, options.budget_s, [&] {
      StatusOr<RefineResult> r = Refine(d, refine);
      if (!r.ok()) {
        failure = r.status();
      } else if (!r.value().solve.converged || !r.value().covariances) {
        failure = Status::Error("map size " + std::to_string(L) + ": the smoother did not converge or has no covariance");
      }
    });
    if (!failure.ok()) return failure;
    points.push_back(p);
    if (options.progress) {
      std::ostringstream line;
      line << "map size " << L << ": " << p.observations << " observations, EKF " << p.ekf_s << " s (state "
           << p.ekf_state << "), batch " << p.batch_s << " s";
      options.progress(line.str());
    }
  }
  return points;
}

Status WriteMapSizeCsv(const std::string& dir, const std::vector<MapSizePoint>& points) {
  std::ostringstream csv;
  csv.precision(6);
  csv << "#landmarks,observations,ekf_state,ekf [s],batch [s]\n";
  for (const MapSizePoint& p : points) {
    csv << p.landmarks << ',' << p.observations << ',' << p.ekf_state << ',' << p.ekf_s << ',' << p.batch_s << '\n';
  }
  return WriteFileAtomically(dir + "/timing_vs_map_size.csv", csv.str());
}

}  // namespace obslam::evaluation
