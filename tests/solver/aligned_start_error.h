#ifndef OBSLAM_TESTS_SOLVER_ALIGNED_START_ERROR_H_
#define OBSLAM_TESTS_SOLVER_ALIGNED_START_ERROR_H_

// The error of an EKF's aligned start (its first recorded epoch: the
// window's epochs are predictions, not updates) in velocity and tilt, and
// its NEES in those 5 dof against the start's covariance. Attitude errors
// psi with C_true = Exp(-psi) C_hat (ins_error_model.h).

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "obslam/core/dataset.h"
#include "obslam/core/so3.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/core/units.h"
#include "obslam/solver/ekf_run.h"

namespace obslam::testing {

struct StartError {
  double tilt_deg = 0.0;  // |psi_x, psi_y|
  double nees = 0.0;      // 5 dof
};

inline StartError AlignedStartError(const Dataset& d, const EkfResult& r) {
  const NavState truth = GroundTruth::FromDataset(d).value().At(r.estimate.t_ns.front());
  const NavState& x = r.estimate.states.front();
  const Eigen::Vector3d psi = -Log(truth.C_nb * x.C_nb.transpose());
  Eigen::Matrix<double, 5, 1> e;
  e << truth.v_n - x.v_n, psi.head<2>();
  const Eigen::Matrix<double, 9, 9>& P9 = r.estimate.covariances.front();
  Eigen::Matrix<double, 5, 5> P;
  P << P9.block<3, 3>(3, 3), P9.block<3, 2>(3, 6), P9.block<2, 3>(6, 3), P9.block<2, 2>(6, 6);
  return {psi.head<2>().norm() * kRadToDeg, e.dot(P.ldlt().solve(e))};
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_SOLVER_ALIGNED_START_ERROR_H_
