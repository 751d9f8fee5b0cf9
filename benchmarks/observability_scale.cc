// Observability analysis at scale: a 1,000 s flight with a 25 Hz camera, 1,000
// landmarks (about 20 in view at a time) and a new specific force every 10 s.
// Target (issue 2): the whole analysis (PWCS LOMs and TOM, time-varying TOM,
// null spaces, gauge table) under 2 s and 200 MB peak on one core.
// Then, on small flights, the landmark-eliminated path against the dense SVD.
//
//   build/benchmarks/observability_scale [--runs=5] [--duration_s=1000] [--landmarks=1000]
//                                        [--compare_max_s=120]

#include <cmath>
#include <cstdio>
#include <random>

#include <gflags/gflags.h>

#include "benchmark_utils.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/subspace.h"

DEFINE_int32(runs, 5, "timed runs (the median is reported)");
DEFINE_double(duration_s, 1000.0, "flight duration [s]");
DEFINE_int32(landmarks, 1000, "number of landmarks");
DEFINE_double(compare_max_s, 120.0, "longest small flight of the dense-vs-eliminated comparison [s]");

namespace obslam::benchmarks {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Level flight east at 7 m/s, 100 m up, weaving north and south (segments of
// 10 s with lateral specific force +-0.2 m/s^2 in the pattern + - - +), a
// downward camera with a 45 deg half-angle, landmarks scattered on the ground
// along the track.
Scenario Flight(double duration_s, int num_landmarks, double camera_hz, std::uint32_t seed) {
  Scenario s;
  s.name = "weave";
  s.source = "benchmark";
  s.initial.p_n = {0, 0, 100};
  s.initial.v_n = {7, 0, 0};
  const int segments = std::max(1, static_cast<int>(std::round(duration_s / 10.0)));
  const double pattern[4] = {0.2, -0.2, -0.2, 0.2};
  for (int j = 0; j < segments; ++j) {
    s.trajectory.segments.push_back({duration_s / segments, {0.0, pattern[j % 4], 9.81}});
  }
  const auto trajectory = MakeTrajectory(s);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> lateral(-90.0, 90.0);
  for (int l = 0; l < num_landmarks; ++l) {
    const TimeNs t = trajectory->start_ns() +
                     (trajectory->end_ns() - trajectory->start_ns()) * (l + 0.5) / num_landmarks;
    const Eigen::Vector3d p = trajectory->Sample(t).state.p_n;
    s.landmarks.push_back({l + 1, {p.x(), p.y() + lateral(rng), 0.0}, false});
  }
  s.camera.rate_hz = camera_hz;
  s.camera.fov_half_angle_rad = 45.0 * kDeg;
  return s;
}

void LargeFlight() {
  const Scenario s = Flight(FLAGS_duration_s, FLAGS_landmarks, 25.0, 1);
  const auto trajectory = MakeTrajectory(s);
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
  std::printf("analysis: median %.3f s over %d runs (target < 2 s); peak RSS %.0f MB "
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
                  MaxPrincipalAngle(a.rank.null_space, b.rank.null_space));
    }
  }
  std::printf("  (t: whole analysis, both TOMs and the LOMs, median of 3)\n");
}

}  // namespace
}  // namespace obslam::benchmarks

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  obslam::benchmarks::LargeFlight();
  obslam::benchmarks::FastAgainstDense();
  return 0;
}
