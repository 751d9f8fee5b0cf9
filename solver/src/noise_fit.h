#ifndef OBSLAM_SOLVER_SRC_NOISE_FIT_H_
#define OBSLAM_SOLVER_SRC_NOISE_FIT_H_

// The variance factors of noise_consistency.h from a factorization computed
// for something else (the marginal covariances'), so that both cost one.

#include <set>
#include <vector>

#include <ceres/crs_matrix.h>
#include <ceres/problem.h>

#include "obslam/solver/noise_consistency.h"
#include "selected_inverse.h"
#include "solve_form.h"

namespace obslam::internal {

// The solve form's residual blocks, kind after kind (factor_kind.h): the row
// order FitNoise expects of J and the residuals.
std::vector<ceres::ResidualBlockId> ResidualsByKind(const SolveForm& form);

// J and residuals: the solve form evaluated over ResidualsByKind(form), any
// column order; S: the selected inverse of J^T J; excluded as in
// ComputeNoiseConsistency.
NoiseConsistency FitNoise(const SmootherProblem& p, const SolveForm& form, const std::vector<double>& residuals,
                          const ceres::CRSMatrix& J, const SelectedInverse& S, const std::set<int>& excluded);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_NOISE_FIT_H_
