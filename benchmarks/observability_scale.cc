// Observability analysis at scale: a 1,000 s flight with a 25 Hz camera, 1,000
// landmarks (about 20 in view at a time) and a new specific force every 10 s.
// Target: the whole analysis (observation schedule, PWCS LOMs and TOM,
// time-varying TOM, null spaces, observable modes, gauge table) within 0.3 s
// and 200 MB peak on one core.
// Then, on small flights, the landmark-eliminated path against the dense SVD.
//
//   build/benchmarks/observability_scale [--runs=5] [--duration_s=1000] [--landmarks=1000]
//                                        [--compare_max_s=120]

#include <cstdio>

#include <gflags/gflags.h>

#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/diagnostics/observability_analysis.h"

DEFINE_int32(runs, 5, "timed runs (the median is reported)");
DEFINE_double(duration_s, 1000.0, "flight duration [s]");
DEFINE_int32(landmarks, 1000, "number of landmarks");
DEFINE_double(compare_max_s, 120.0, "longest small flight of the dense-vs-eliminated comparison [s]");

namespace obslam::evaluation {
namespace {

// The flight of benchmark_flights.h with a 25 Hz camera; IMU unused here.
Scenario Flight(double duration_s, int num_landmarks, double camera_hz, std::uint32_t seed) {
  return WeaveFlight(duration_s, num_landmarks, 100.0, camera_hz, seed);
}

void LargeFlight() {
  const Scenario s = Flight(FLAGS_duration_s, FLAGS_landmarks, 25.0, 1);
  const auto trajectory = MakeTrajectory(s).value();
  const ObservationSchedule schedule = BuildObservationSchedule(s, *trajectory).value();
  std::printf("flight: %.0f s, %zu segments, %d landmarks, %zu camera epochs, %zu observations "
              "(%.1f in view on average)\n",
              FLAGS_duration_s, s.trajectory.segments.size(), FLAGS_landmarks,
              schedule.epochs.size(), schedule.num_observations,
              static_cast<double>(schedule.num_observations) / static_cast<double>(schedule.epochs.size()));

  const double rss_before = PeakRssMb();
  StatusOr<ObservabilityReport> report = Status::Error("not run");
  const double seconds = MedianSeconds(FLAGS_runs, [&] { report = AnalyzeObservability(s, {}); });
  if (!report.ok()) {
    std::printf("analysis failed: %s\n", report.status().message().c_str());
    return;
  }
  const ObservabilityReport& r = report.value();
  std::printf("analysis: median %.3f s over %d runs (target <= 0.3 s); peak RSS %.0f MB "
              "(%.0f MB before the analysis; target < 200 MB)\n",
              seconds, FLAGS_runs, PeakRssMb(), rss_before);
  std::printf("  PWCS TOM:         %s, %d rows, rank %d of %d, nullity %d, gap %.2g\n",
              ToString(r.pwcs.method).c_str(), r.pwcs.rows, r.pwcs.rank.rank, r.states,
              r.pwcs.rank.nullity(), r.pwcs.rank.gap);
  std::printf("  time-varying TOM: %s, %d rows, rank %d of %d, nullity %d, gap %.2g\n",
              ToString(r.time_varying.method).c_str(), r.time_varying.rows, r.time_varying.rank.rank,
              r.states, r.time_varying.rank.nullity(), r.time_varying.rank.gap);
  std::string names;
  for (const std::string& g : r.time_varying.null_space.gauges) names += " " + g;
  std::printf("  time-varying null space:%s (unexplained: %zu)\n", names.c_str(),
              r.time_varying.null_space.unexplained.size());
}

void FastAgainstDense() {
  std::printf("\nlandmark-eliminated vs dense SVD on small flights:\n");
  std::printf("  %-10s %-9s %-13s %-6s %-6s %-8s %-8s %s\n", "duration", "landmarks", "TOM", "dense",
              "fast", "t dense", "t fast", "max principal angle [rad]");
  for (const auto& [duration, landmarks] : std::vector<std::pair<double, int>>{{20, 10}, {60, 30}, {120, 60}}) {
    if (duration > FLAGS_compare_max_s) break;
    const Scenario s = Flight(duration, landmarks, 25.0, 2);
    for (bool pwcs : {true, false}) {
      ObservabilityReport dense, fast;
      ObservabilityOptions o;
      o.method = TomMethod::kDense;
      const double t_dense = MedianSeconds(3, [&] { dense = AnalyzeObservability(s, o).value(); });
      o.method = TomMethod::kEliminated;
      const double t_fast = MedianSeconds(3, [&] { fast = AnalyzeObservability(s, o).value(); });
      const SubspaceAnalysis& a = pwcs ? dense.pwcs : dense.time_varying;
      const SubspaceAnalysis& b = pwcs ? fast.pwcs : fast.time_varying;
      std::printf("  %-10.0f %-9d %-13s %-6d %-6d %-8.3f %-8.3f %.2e\n", duration, landmarks,
                  pwcs ? "PWCS" : "time-varying", a.rank.rank, b.rank.rank, t_dense, t_fast,
                  MaxNullSpaceAngle(a.rank, b.rank));
    }
  }
  std::printf("  (t: whole analysis, both TOMs and the LOMs, median of 3)\n");
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  obslam::evaluation::LargeFlight();
  obslam::evaluation::FastAgainstDense();
  return 0;
}
