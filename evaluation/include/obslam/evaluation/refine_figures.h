#ifndef OBSLAM_EVALUATION_REFINE_FIGURES_H_
#define OBSLAM_EVALUATION_REFINE_FIGURES_H_

// What the refine benchmarks report of one refinement run as the command
// line runs it (filter initialisation, solve, rounds, covariances of every
// state and landmark). Plain data: it crosses InChildProcess's pipe.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/solver/refine.h"

namespace obslam::evaluation {

// Per kRefinePhases, [MB]; 0: not measured.
using PhaseMemoryMb = std::array<double, kRefinePhases.size()>;

// r.peak_memory_mb as PhaseMemoryMb.
PhaseMemoryMb PhaseMemoryOf(const RefineResult& r);
// "build 111, first solve 338, ...".
std::string PhaseMemoryText(const PhaseMemoryMb& phase_mb);

struct RefineFigures {
  double wall_s = 0.0;
  double init_s = 0.0;        // the filter pass and every solve before the last
  double solve_s = 0.0;       // init_s and the last solve
  double covariance_s = 0.0;
  double rss_mb = 0.0;        // peak RSS of the process so far
  PhaseMemoryMb phase_mb = {};  // RefineResult::peak_memory_mb
  double rmse_m = 0.0;        // position RMSE after the 4-DoF alignment
  int keyframes = 0, landmarks = 0, observations = 0, iterations = 0;
  bool ok = false;            // converged, with covariances
};

// Refines d with covariances and the smoother's `options` (progress off),
// with the peak memory of each phase.
RefineFigures MeasureRefine(const Dataset& d, const SmootherOptions& options);

// The run of median wall time among `runs` MeasureRefine runs, each in a
// child process (its own peak RSS); nothing when no run converged.
std::optional<RefineFigures> MedianRefine(const Dataset& d, const SmootherOptions& options, int runs);

// "30,60,120" -> {30, 60, 120}; nothing when an item is not a positive
// number ("" -> {}).
std::optional<std::vector<double>> ParseList(const std::string& text);

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_REFINE_FIGURES_H_
