#include "obslam/diagnostics/dataset_gauges.h"

#include <memory>
#include <set>

#include "obslam/core/enum_names.h"
#include "obslam/solver/batch_smoother.h"
#include "obslam/solver/pixel_track_warnings.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

namespace {
constexpr std::pair<Linearization, const char*> kLinearizations[] = {{Linearization::kSolution, "solution"},
                                                                     {Linearization::kInitial, "initial"}};
}  // namespace

std::string ToString(Linearization at) { return EnumName(at, kLinearizations); }
bool FromString(std::string_view text, Linearization* at) { return LookupEnumName(text, kLinearizations, at); }

StatusOr<GaugeReport> AnalyzeDatasetGauges(const Dataset& dataset, const SmootherOptions& smoother,
                                           GaugeOptions options, Linearization at) {
  StatusOr<std::unique_ptr<SmootherProblem>> problem = SmootherProblem::Build(dataset, smoother);
  if (!problem.ok()) return problem.status();
  SmootherProblem* p = problem.value().get();
  std::vector<std::string> warnings;
  if (at == Linearization::kSolution) {
    const SolveReport solve = Solve(smoother, p);
    if (!solve.converged) return Status::Error("the solve did not converge (" + solve.termination + ")");
    warnings = solve.warnings;
  }
  for (std::string& w : PixelTrackWarnings(*p)) warnings.push_back(std::move(w));
  // (A pixel-track dataset's landmarks.csv is the simulator's map, not the
  // problem's: the tracks not triangulated are in the warnings above.)
  if (dataset.landmarks && dataset.config.camera.model != CameraModel::kPinhole) {
    std::set<int> in_problem;
    for (int l = 0; l < p->num_landmarks(); ++l) in_problem.insert(p->landmark_id(l));
    for (const LandmarkSpec& lm : *dataset.landmarks) {
      if (!lm.known && in_problem.count(lm.id) == 0) options.unobserved_landmarks.push_back(lm);
    }
  }
  StatusOr<GaugeReport> report = AnalyzeGauges(p, options);
  if (report.ok()) report.value().warnings = std::move(warnings);
  return report;
}

}  // namespace obslam
