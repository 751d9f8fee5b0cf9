#include "obslam/report/truth_evaluation.h"

namespace obslam {

TruthEvaluation EvaluateAgainstTruth(const Dataset& dataset, const RefineResult& result) {
  return EvaluateAgainstTruth(dataset, result.Estimate(), result.problem->gauge() == GaugeMode::kFree);
}

TruthEvaluation EvaluateAgainstTruth(const Dataset& dataset, const EkfResult& result) {
  if (result.options.variant == EkfVariant::kTruth) return {};
  return EvaluateAgainstTruth(dataset, result.estimate, /*align=*/false);
}

}  // namespace obslam
