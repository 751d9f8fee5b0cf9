#ifndef OBSLAM_SOLVER_LINEAR_ERROR_STATE_PROBLEM_H_
#define OBSLAM_SOLVER_LINEAR_ERROR_STATE_PROBLEM_H_

// The paper's linear error-state model as a batch least-squares problem: the
// system whose null space the paper's PWCS total observability matrix
// describes.
//
// Parameters: the vehicle error state dX_i = (dp, dv, psi) at the epochs
// t_j + i T_j of every segment j of a PwcsModel (T_j = Delta_j / n_j with
// n_j = max(3, ceil(Delta_j / T)) for the requested period T), the last one at
// the end of the flight, and dm_c per landmark. Factors, linear and unit
// weighted (the null space, not an estimate, is what the problem is for):
//   dynamics     dX_{i+1} - e^{F_j T_j} dX_i                 (9 rows)
//   observation  H_cj dX_i + dm_c (3 rows) for every landmark c segment j
//                sees, at its first, middle and last epoch, with H_cj frozen
//                at the segment start (r_cj = m_c - p(t_j)).
// Three distinct epochs per segment make the observation rows span the LOM's
// rows H, H F, H F^2 (e^{F dt} is quadratic in dt: a Vandermonde system), so
// the null space of the Jacobian restricted to (dX_0, dm) is the null space of
// the PWCS TOM; more epochs would add rows, not information, and fill (every
// epoch of a segment coupled to each of its landmarks).

#include <array>
#include <memory>
#include <vector>

#include <ceres/problem.h>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/pwcs_model.h"
#include "obslam/solver/block_array.h"

namespace obslam {

class LinearErrorStateProblem {
 public:
  static std::unique_ptr<LinearErrorStateProblem> Build(const PwcsModel& model, double period_s,
                                                         AttitudeSign sign = AttitudeSign::kConsistent);

  ceres::Problem& problem() { return *problem_; }
  int num_states() const { return static_cast<int>(states_.size()); }
  int num_landmarks() const { return static_cast<int>(landmarks_.size()); }
  // Every block, states first (in time order), then landmarks.
  std::vector<double*> parameter_blocks();

 private:
  LinearErrorStateProblem() = default;
  std::unique_ptr<ceres::Problem> problem_;
  BlockArray<std::array<double, 9>> states_;  // Ceres points into both
  BlockArray<std::array<double, 3>> landmarks_;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_LINEAR_ERROR_STATE_PROBLEM_H_
