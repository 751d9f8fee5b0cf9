#include <cstdio>
#include <iostream>
#include <utility>
#include <vector>

#include "commands.h"
#include "flags.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/message_text.h"
#include "obslam/core/resident_memory.h"
#include "obslam/core/text_table.h"
#include "obslam/diagnostics/gauge_analysis.h"
#include "obslam/report/estimator_summary.h"
#include "obslam/report/truth_evaluation.h"
#include "obslam/solver/refine.h"
#include "smoother_flags.h"

namespace obslam::apps {

namespace {

// "imu 9.7, camera 1.02 (sigma scaled: imu 3.1, camera 1)".
std::string NoiseFitLine(const NoiseConsistency& fit, const std::vector<std::pair<NoiseGroup, double>>& scales) {
  std::string line;
  for (const NoiseGroupFit& g : fit.groups) {
    if (g.group == NoiseGroup::kPriors) continue;
    line += (line.empty() ? "" : ", ") + ToString(g.group) + " " + FormatG(g.VarianceFactor(), 3);
  }
  if (!scales.empty()) {
    std::string applied;
    for (const auto& [group, scale] : scales) applied += (applied.empty() ? "" : ", ") + ToString(group) + " " + FormatG(scale, 3);
    line += " (sigmas scaled: " + applied + ")";
  }
  return line;
}

// "181 (build 40, first solve 120, ...)": the peak and each phase's [MB].
std::string PeakMemoryLine(const std::vector<std::pair<std::string, double>>& phases) {
  std::string each;
  for (const auto& [phase, mb] : phases) each += (each.empty() ? "" : ", ") + phase + " " + FormatF(mb, 0);
  return FormatF(PhaseMemory::Peak(phases), 0) + " (" + each + ")";
}

}  // namespace

int RunRefine() {
  if (FLAGS_dataset.empty()) return UsageError("refine needs --dataset DIR");
  if (FLAGS_out.empty()) return UsageError("refine needs --out DIR");
  RefineOptions options;
  std::string error;
  if (!SmootherOptionsFromFlags(&options.smoother, &error)) return UsageError(error);
  options.covariance = FLAGS_covariance;
  options.memory_per_phase = true;
  if (!FromString(FLAGS_noise_model, &options.noise_model)) {
    return UsageError("--noise_model must be stated or estimated, got " + QuoteForMessage(FLAGS_noise_model));
  }
  StatusOr<OutputFolder> out = PrepareOutFolder("refine", "", {FLAGS_dataset});
  if (!out.ok()) return Fail(out.status().message());

  StatusOr<Dataset> dataset = ReadDatasetOfFlags("refine");
  if (!dataset.ok()) return Fail(dataset.status().message());
  StatusOr<RefineResult> result = Refine(dataset.value(), options);
  if (!result.ok()) return Fail(result.status().message());
  const RefineResult& r = result.value();
  const TruthEvaluation truth = EvaluateAgainstTruth(dataset.value(), r);
  const nlohmann::ordered_json summary = RefineSummaryJson(r, truth);
  for (const auto& w : summary["warnings"]) std::cerr << "refine: warning: " << w.get<std::string>() << "\n";
  if (!r.solve.converged) {
    return Fail("the solve did not converge (" + r.solve.termination + "); nothing written to " + FLAGS_out);
  }
  if (Status s = WriteEstimateFolder(&out.value(), r.Estimate(), summary.dump(2) + "\n"); !s.ok()) {
    return Fail(s.message());
  }

  const SmootherProblem& p = *r.problem;
  TextTable table({"", ""});
  table.AddRow({"keyframes, landmarks", std::to_string(p.num_keyframes()) + ", " + std::to_string(p.num_landmarks())});
  table.AddRow({"observations", std::to_string(p.num_observations())});
  table.AddRow({"gauge, biases", ToString(p.gauge()) + ", " + ToString(p.bias_mode())});
  table.AddRow({"iterations", std::to_string(r.solve.iterations) + " (+" +
                                  std::to_string(r.solve.initialization_iterations) + " initialising), " +
                                  r.solve.linear_solver});
  table.AddRow({"cost", FormatG(r.solve.initial_cost, 4) + " -> " + FormatG(r.solve.final_cost, 4)});
  table.AddRow({"wall time [s]", FormatF(r.wall_time_s, 3) + " (solve " + FormatF(r.solve.total_s, 3) +
                                     ", covariance " + FormatF(r.covariances ? r.covariances->seconds : 0.0, 3) + ")"});
  if (!r.peak_memory_mb.empty()) table.AddRow({"peak memory [MB]", PeakMemoryLine(r.peak_memory_mb)});
  table.AddRow({"gauge", GaugeSummaryLine(r.problem.get())});
  if (r.covariances) table.AddRow({"covariance gauge", r.covariances->gauge});
  if (r.covariances && r.covariances->shift > 0.0) {
    table.AddRow({"covariance", "shifted by " + FormatG(r.covariances->shift, 1) +
                                    ": the weakest directions are beyond double precision, their variances are "
                                    "lower bounds (summary.json: covariance_note)"});
  }
  if (!r.covariance_error.empty()) table.AddRow({"covariance", "not computed: " + r.covariance_error});
  if (r.noise) table.AddRow({"noise variance factors", NoiseFitLine(*r.noise, r.noise_scales)});
  AddRmseRows(truth, &table);
  std::cout << "Refined " << FLAGS_dataset << " -> " << FLAGS_out << "\n" << table.Render();
  return 0;
}

}  // namespace obslam::apps
