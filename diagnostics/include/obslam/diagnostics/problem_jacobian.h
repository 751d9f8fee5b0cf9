#ifndef OBSLAM_DIAGNOSTICS_PROBLEM_JACOBIAN_H_
#define OBSLAM_DIAGNOSTICS_PROBLEM_JACOBIAN_H_

// The stacked Jacobian of a smoother problem (smoother_problem.h), from
// ceres::Problem::Evaluate, in the tangent coordinates of its blocks:
// (dp, dv, psi) per keyframe — the error state of the observability matrices —,
// (b_a, b_g) per bias block, dm per landmark.
//
// Blocks held constant (a held bias model, surveyed landmarks) have no columns:
// they are listed, not counted as null directions. A keyframe whose manifold
// holds tangent directions (the fixed gauge's first position and yaw) has
// columns for its free directions only, and `held` names the others.
//
// The factors are chosen by kind (solver/factor_kind.h): e.g. IsData for the
// data (IMU, bias random walk, observations of estimated landmarks),
// IsAbsolute for what sees the gauge, AnyFactor for the problem as posed.

#include <functional>
#include <string>
#include <vector>

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

#include "obslam/solver/factor_kind.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

using FactorSelection = std::function<bool(FactorKind)>;
inline bool AnyFactor(FactorKind) { return true; }

struct JacobianBlock {
  enum class Kind { kState, kBias, kLandmark };
  Kind kind = Kind::kState;
  int index = 0;       // keyframe, bias block, or landmark index
  int offset = -1;     // first column; -1 when held constant
  // Column of each tangent direction (9 for states, 6 biases, 3 landmarks),
  // -1 for a held direction.
  std::vector<int> columns;
  std::string name;    // "x12", "b0", "m7"
  // Name of column `columns[i]`'s direction: "x12.dp_x", "b0.ba_z", "m7_y".
  std::string DirectionName(int i) const;
};

struct ProblemJacobian {
  ceres::CRSMatrix J;
  int columns = 0;
  std::vector<JacobianBlock> states, biases, landmarks;
  std::vector<std::string> held;  // held blocks and directions, described

  // Adds a landmark that no factor sees (three empty columns), e.g. one of
  // the map that was never observed.
  void AddUnobservedLandmark(int id);
  // The name of a column ("x12.dp_x").
  std::string ColumnName(int column) const;
};

// The Jacobian of the residuals of `problem` at its current parameter values,
// in tangent coordinates, with the columns of `blocks` in that order (none of
// them held constant).
ceres::CRSMatrix StackedJacobian(ceres::Problem* problem, const std::vector<double*>& blocks);

// The Jacobian over every block of the problem, with the residuals of the
// selected kinds. free_first_state: give the first keyframe its whole tangent
// even if the problem holds part of it (for comparisons with a TOM).
ProblemJacobian ExtractJacobian(SmootherProblem* problem, const FactorSelection& select,
                                bool free_first_state = false);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_PROBLEM_JACOBIAN_H_
