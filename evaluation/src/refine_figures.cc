#include "obslam/evaluation/refine_figures.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <sstream>

#include "obslam/core/resident_memory.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/evaluation/benchmark_utils.h"
#include "obslam/solver/refine.h"

namespace obslam::evaluation {

RefineFigures MeasureRefine(const Dataset& d, const SmootherOptions& smoother) {
  RefineFigures f;
  RefineOptions options;
  options.smoother = smoother;
  options.smoother.progress = false;
  options.memory_per_phase = true;
  const auto start = std::chrono::steady_clock::now();
  StatusOr<RefineResult> r = Refine(d, options);
  f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!r.ok() || !r.value().solve.converged || !r.value().covariances) return f;
  const RefineResult& result = r.value();
  f.ok = true;
  f.init_s = result.solve.initialization_s;
  f.solve_s = result.solve.total_s;
  f.covariance_s = result.covariances->seconds;
  f.iterations = result.solve.iterations;
  f.keyframes = result.problem->num_keyframes();
  f.landmarks = result.problem->num_landmarks();
  f.observations = result.problem->num_observations();
  const TruthEvaluation e = EvaluateAgainstTruth(d, result.Estimate(), /*align=*/true);
  if (e.rmse) f.rmse_m = e.rmse->position_m;
  // The phases reset the process's peak (resident_memory.h): it is their
  // maximum, or the evaluation's after them.
  f.phase_mb = PhaseMemoryOf(result);
  f.rss_mb = std::max(PeakRssMb(), PhaseMemory::Peak(result.peak_memory_mb));
  return f;
}

PhaseMemoryMb PhaseMemoryOf(const RefineResult& r) {
  PhaseMemoryMb phase_mb{};
  for (std::size_t i = 0; i < phase_mb.size() && i < r.peak_memory_mb.size(); ++i) {
    phase_mb[i] = r.peak_memory_mb[i].second;
  }
  return phase_mb;
}

std::string PhaseMemoryText(const PhaseMemoryMb& phase_mb) {
  std::string text;
  for (std::size_t i = 0; i < phase_mb.size(); ++i) {
    if (phase_mb[i] <= 0.0) continue;
    char item[48];
    std::snprintf(item, sizeof(item), "%s%s %.0f", text.empty() ? "" : ", ", kRefinePhases[i], phase_mb[i]);
    text += item;
  }
  return text;
}

std::optional<RefineFigures> MedianRefine(const Dataset& d, const SmootherOptions& options, int runs) {
  std::vector<RefineFigures> done;
  for (int i = 0; i < std::max(1, runs); ++i) {
    const std::optional<RefineFigures> f = InChildProcess([&] { return MeasureRefine(d, options); });
    if (f && f->ok) done.push_back(*f);
  }
  if (done.empty()) return std::nullopt;
  std::sort(done.begin(), done.end(),
            [](const RefineFigures& a, const RefineFigures& b) { return a.wall_s < b.wall_s; });
  return done[done.size() / 2];
}

std::optional<std::vector<double>> ParseList(const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !(v > 0.0) || !std::isfinite(v)) return std::nullopt;
    out.push_back(v);
  }
  return out;
}

}  // namespace obslam::evaluation
