#ifndef OBSLAM_DIAGNOSTICS_SRC_SHIFTED_QR_H_
#define OBSLAM_DIAGNOSTICS_SRC_SHIFTED_QR_H_

// SuiteSparseQR's factor of a Jacobian stacked over a shift,
//   [J; sqrt(beta) I] E = Q R   (E a fill-reducing column permutation),
// so that R^T R = E^T (J^T J + beta I) E, and solves with J^T J + beta I by
// two triangular solves with R. Unlike a Cholesky factor of J^T J, R comes
// from orthogonal transformations of J itself: its backward error is
// eps |J|, not eps |J|^2, so the smallest singular directions of J keep their
// accuracy (eps sigma_max / gap instead of eps sigma_max^2 / gap^2).

#include <memory>
#include <vector>

#include <ceres/crs_matrix.h>
#include <suitesparse/cholmod.h>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "obslam/core/status.h"

namespace obslam::internal {

class ShiftedQr {
 public:
  static StatusOr<std::unique_ptr<ShiftedQr>> Factor(const ceres::CRSMatrix& J, double sqrt_beta);
  ~ShiftedQr();
  ShiftedQr(const ShiftedQr&) = delete;
  ShiftedQr& operator=(const ShiftedQr&) = delete;

  // (J^T J + beta I)^{-1} X.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& X) const;

 private:
  ShiftedQr();
  using SparseMap = Eigen::Map<const Eigen::SparseMatrix<double, Eigen::ColMajor, long>>;
  SparseMap R() const;

  // Invariant: R_ is SuiteSparseQR's n x n upper-triangular factor (held, not
  // copied: it is the largest allocation of the null-space computation),
  // allocated in common_.
  cholmod_common common_;
  cholmod_sparse* R_ = nullptr;
  std::vector<long> E_;  // column k of R is column E_[k] of J
};

}  // namespace obslam::internal

#endif  // OBSLAM_DIAGNOSTICS_SRC_SHIFTED_QR_H_
