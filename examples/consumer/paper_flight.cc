// Built against an installed obslam (find_package(obslam)): simulates the
// paper's Section-6 flight, estimates it with the batch smoother and the
// invariant EKF, and says which gauge freedoms the time-varying
// observability analysis finds.

#include <cstdio>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/refine.h"

namespace {

int Fail(const obslam::Status& s) {
  std::fprintf(stderr, "paper_flight: %s\n", s.message().c_str());
  return 1;
}

}  // namespace

int main() {
  using namespace obslam;
  const StatusOr<Scenario> scenario = LoadScenario("paper-section-6");
  if (!scenario.ok()) return Fail(scenario.status());
  SimulationOptions simulation;
  simulation.exact_initial = true;
  const StatusOr<SimulatedDataset> flight = SimulateDataset(scenario.value(), simulation);
  if (!flight.ok()) return Fail(flight.status());
  const Dataset& dataset = flight.value().dataset;

  EkfOptions filter;
  filter.variant = EkfVariant::kInvariant;
  const StatusOr<EkfResult> filtered = RunEkf(dataset, filter);
  if (!filtered.ok()) return Fail(filtered.status());
  RefineOptions refine;
  refine.smoother.progress = false;
  const StatusOr<RefineResult> smoothed = Refine(dataset, refine);
  if (!smoothed.ok()) return Fail(smoothed.status());
  const TruthEvaluation filter_truth = EvaluateAgainstTruth(dataset, filtered.value().estimate, /*align=*/false);
  const TruthEvaluation smoother_truth = EvaluateAgainstTruth(
      dataset, smoothed.value().Estimate(), /*align=*/smoothed.value().problem->gauge() == GaugeMode::kFree);
  if (!filter_truth.rmse || !smoother_truth.rmse) return Fail(Status::Error("no ground truth to compare with"));
  std::printf("position RMSE: invariant EKF %.3f m, smoother %.3f m\n", filter_truth.rmse->position_m,
              smoother_truth.rmse->position_m);

  const StatusOr<ObservabilityReport> report = AnalyzeObservability(scenario.value(), ObservabilityOptions{});
  if (!report.ok()) return Fail(report.status());
  for (const GaugeRow& g : report.value().gauges) {
    std::printf("%-14s %s\n", g.name.c_str(), g.time_varying_observable ? "observable" : "unobservable (a gauge)");
  }
  return 0;
}
