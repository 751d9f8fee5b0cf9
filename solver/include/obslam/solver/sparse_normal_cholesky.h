#ifndef OBSLAM_SOLVER_SPARSE_NORMAL_CHOLESKY_H_
#define OBSLAM_SOLVER_SPARSE_NORMAL_CHOLESKY_H_

// CHOLMOD's supernodal Cholesky factorisation of the normal matrix of a
// Jacobian, J^T J + beta I = P^T L L^T P (fill-reducing P), without forming
// J^T J: CHOLMOD factors A A^T of J^T given in compressed columns, which is
// J's compressed rows as they are. Used for marginal covariances
// (marginal_covariance.h) and for the null space of large Jacobians
// (diagnostics).

#include <memory>

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

#include "obslam/core/status.h"

namespace obslam {

namespace internal {
struct CholmodFactor;  // CHOLMOD's common and factor (src/cholmod_factor.h)
}

class SparseNormalCholesky {
 public:
  // Fails (naming the first failing column) if J^T J + beta I is not
  // positive definite.
  static StatusOr<std::unique_ptr<SparseNormalCholesky>> Factor(const ceres::CRSMatrix& J, double beta = 0.0);
  ~SparseNormalCholesky();
  SparseNormalCholesky(const SparseNormalCholesky&) = delete;
  SparseNormalCholesky& operator=(const SparseNormalCholesky&) = delete;

  int size() const { return n_; }
  // (J^T J + beta I)^{-1} B.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& B) const;

  const internal::CholmodFactor& cholmod() const { return *cholmod_; }

 private:
  SparseNormalCholesky() = default;
  std::unique_ptr<internal::CholmodFactor> cholmod_;
  int n_ = 0;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_SPARSE_NORMAL_CHOLESKY_H_
