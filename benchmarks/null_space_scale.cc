// The stacked-Jacobian null space at scale (issue 5): the 600 s flight with
// 6,000 keyframes (10 Hz) and 1,000 landmarks of the smoother benchmark,
// linearised at the smoother's solution. Target: the null space of its
// Jacobian in under 5 s on 2 cores. Printed: the null space of the data
// Jacobian (sparse path) with its iterations, the whole gauge analysis
// (data and posed null spaces, time-varying and PWCS TOMs, the linear
// error-state problem), the solve for comparison, and on a small flight the
// principal angle between the sparse and the dense null space.
//
// First, with ../shared/data present, `obslam gauge` on the dense EuRoC
// example (examples/euroc-v1-02.yaml simulated: the real IMU log, 150
// landmarks each seen by hundreds of keyframes, random-walk biases). Target:
// the analysis within 3 s and the whole command within 200 MB peak.
//
//   build/benchmarks/null_space_scale [--runs=3] [--duration_s=600] [--landmarks=1000] [--euroc=FILE]

#include <cstdio>
#include <filesystem>

#include <gflags/gflags.h>

#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/diagnostics/dataset_gauges.h"
#include "obslam/diagnostics/gauge_analysis.h"
#include "obslam/diagnostics/jacobian_null_space.h"
#include "obslam/diagnostics/problem_jacobian.h"
#include "obslam/diagnostics/subspace.h"
#include "obslam/solver/batch_smoother.h"

DEFINE_int32(runs, 3, "timed runs (the median is reported)");
DEFINE_double(duration_s, 600.0, "flight length [s]");
DEFINE_int32(landmarks, 1000, "number of landmarks");
DEFINE_double(compare_s, 20.0, "flight length [s] of the sparse-vs-dense comparison");
DEFINE_string(euroc, "examples/euroc-v1-02.yaml",
              "the dense EuRoC example, from the repository root (skipped when its data are absent)");

namespace obslam::evaluation {
namespace {

std::unique_ptr<SmootherProblem> Solved(double duration_s, int landmarks, double* solve_s) {
  const Dataset d = SimulateDataset(CorridorFlight(duration_s, landmarks, 10.0, 1), {}).value().dataset;
  SmootherOptions o;
  o.progress = false;
  std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(d, o).value();
  const SolveReport r = Solve(o, p.get());
  if (solve_s != nullptr) *solve_s = r.total_s;
  if (!r.converged) std::printf("warning: the solve did not converge (%s)\n", r.termination.c_str());
  return p;
}

// `obslam gauge --dataset D` of the EuRoC example, D simulated in memory.
void EuRoC() {
  if (!std::filesystem::exists(FLAGS_euroc)) {
    std::printf("%s not found: the EuRoC gauge analysis is skipped\n\n", FLAGS_euroc.c_str());
    return;
  }
  StatusOr<Scenario> scenario = LoadScenarioFile(FLAGS_euroc);
  StatusOr<SimulatedDataset> simulated =
      scenario.ok() ? SimulateDataset(scenario.value(), {}) : StatusOr<SimulatedDataset>(scenario.status());
  if (!simulated.ok()) {
    std::printf("%s: skipped (%s)\n\n", FLAGS_euroc.c_str(), simulated.status().message().c_str());
    return;
  }
  const Dataset& d = simulated.value().dataset;
  SmootherOptions o;
  o.progress = false;
  const double rss_before = PeakRssMb();
  StatusOr<GaugeReport> report = Status::Error("not run");
  const double total_s =
      MedianSeconds(FLAGS_runs, [&] { report = AnalyzeDatasetGauges(d, o, {}, Linearization::kSolution); });
  if (!report.ok()) {
    std::printf("%s: %s\n\n", FLAGS_euroc.c_str(), report.status().message().c_str());
    return;
  }
  const GaugeReport& r = report.value();
  std::printf("EuRoC gauge analysis (%s): Jacobian %d x %d\n", FLAGS_euroc.c_str(), r.data.rows, r.data.columns);
  std::printf("  analysis %.3f s (target <= 3 s), of it the data null space %.3f s (%d iterations, nullity %d, "
              "%d zero columns deflated); with the solve %.3f s median of %d\n",
              r.seconds, r.data.seconds, r.data.iterations, r.data.nullity(), r.data.deflated, total_s, FLAGS_runs);
  std::printf("  peak RSS %.0f MB (%.0f MB with the dataset alone; target <= 200 MB)\n\n", PeakRssMb(), rss_before);
}

int Run() {
  EuRoC();
  double solve_s = 0.0;
  std::unique_ptr<SmootherProblem> p = Solved(FLAGS_duration_s, FLAGS_landmarks, &solve_s);
  const ProblemJacobian J = ExtractJacobian(p.get(), IsData, true);
  std::printf("flight: %.0f s, %d keyframes, %d landmarks, %d observations; Jacobian %d x %d, %zu nonzeros\n",
              FLAGS_duration_s, p->num_keyframes(), p->num_landmarks(), p->num_observations(), J.J.num_rows,
              J.J.num_cols, J.J.values.size());
  std::printf("smoother solve (for scale): %.3f s\n\n", solve_s);

  NullSpaceOptions sparse;
  sparse.method = NullSpaceMethod::kSparse;
  JacobianNullSpace n;
  const double null_s = MedianSeconds(FLAGS_runs, [&] { n = ComputeJacobianNullSpace(J.J, sparse).value(); });
  std::printf("data Jacobian null space (sparse): %.3f s median of %d (target < 5 s)\n", null_s, FLAGS_runs);
  std::printf("  nullity %d, %d iterations, block %d, gap %.3g, max |J_s n| / sigma_max %.2g, last turn %.2g rad\n",
              n.nullity(), n.iterations, n.block, n.gap, n.max_residual, n.last_change_rad);

  GaugeReport report;
  const double gauge_s = MedianSeconds(FLAGS_runs, [&] { report = AnalyzeGauges(p.get()).value(); });
  std::printf("\nwhole gauge analysis: %.3f s median (peak RSS so far %.0f MB)\n", gauge_s, PeakRssMb());
  std::printf("  data null space %.3f s, posed %.3f s, time-varying TOM %.3f s, PWCS TOM %.3f s, linear problem %.3f s\n",
              report.data.seconds, report.posed_seconds, report.time_varying.seconds, report.pwcs.seconds,
              report.linear_model.seconds);
  std::printf("  time-varying TOM: nullity %d vs %d, largest angle %.2g rad\n", report.time_varying.tom_nullity,
              report.time_varying.jacobian_nullity, report.time_varying.max_principal_angle_rad);
  std::printf("  PWCS TOM: nullity %d vs %d;%s\n", report.pwcs.tom_nullity, report.pwcs.jacobian_nullity,
              report.pwcs.differences.empty() ? " no difference" : (" " + report.pwcs.differences[0]).c_str());
  std::printf("  linear error-state problem vs PWCS TOM: nullity %d vs %d, largest angle %.2g rad\n",
              report.linear_model.jacobian_nullity, report.linear_model.tom_nullity,
              report.linear_model.max_principal_angle_rad);

  std::unique_ptr<SmootherProblem> small = Solved(FLAGS_compare_s, std::max(2, FLAGS_landmarks / 30), nullptr);
  const ProblemJacobian Js = ExtractJacobian(small.get(), IsData, true);
  NullSpaceOptions dense;
  dense.method = NullSpaceMethod::kDense;
  const JacobianNullSpace a = ComputeJacobianNullSpace(Js.J, dense).value();
  const JacobianNullSpace b = ComputeJacobianNullSpace(Js.J, sparse).value();
  std::printf("\nsparse vs dense on a %.0f s flight (%d columns): nullity %d vs %d, largest principal angle %.2g rad"
              " (target < 1e-8); dense %.3f s, sparse %.3f s\n",
              FLAGS_compare_s, Js.J.num_cols, b.nullity(), a.nullity(), MaxPrincipalAngle(a.basis, b.basis),
              a.seconds, b.seconds);
  return 0;
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return obslam::evaluation::Run();
}
