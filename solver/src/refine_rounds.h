#ifndef OBSLAM_SOLVER_SRC_REFINE_ROUNDS_H_
#define OBSLAM_SOLVER_SRC_REFINE_ROUNDS_H_

// What refine's rounds after the first solve share (refine.cc,
// noise_estimation.cc): solving a rebuilt problem again from the solution, and
// the outlier tracks at a solution.

#include <memory>
#include <set>
#include <string>

#include "obslam/solver/refine.h"

namespace obslam::internal {

// Replaces r's converged problem by `again`, built from the same keyframes,
// and solves it from there; the reports add up. When that solve does not
// converge, r keeps its problem and solution, with a warning naming `why`
// (the iterations spent count all the same); returns whether it converged.
bool SolveAgain(std::unique_ptr<SmootherProblem> again, const RefineOptions& options, const std::string& why,
                RefineResult* r);

// The landmark slots of the pixel tracks whose residuals the pixel noise does
// not explain at p's solution (chi-square above its 99.9% point; refine.cc),
// none without pixel tracks.
std::set<int> OutlierSlots(const SmootherProblem& p);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_REFINE_ROUNDS_H_
