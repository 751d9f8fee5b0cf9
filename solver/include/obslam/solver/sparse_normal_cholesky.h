#ifndef OBSLAM_SOLVER_SPARSE_NORMAL_CHOLESKY_H_
#define OBSLAM_SOLVER_SPARSE_NORMAL_CHOLESKY_H_

// CHOLMOD's supernodal Cholesky factorisation of the normal matrix of a
// column-scaled Jacobian, (J D)^T (J D) + beta I = P^T L L^T P (D diagonal,
// fill-reducing P), the normal matrix formed in dense blocks (src/normal_matrix.h).
// Used for the marginal covariances (marginal_covariance.h).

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
  // column_scale: the diagonal of D, one entry per column of J. Fails (naming
  // the first failing column) if the matrix is not positive definite.
  static StatusOr<std::unique_ptr<SparseNormalCholesky>> Factor(const ceres::CRSMatrix& J,
                                                                const Eigen::VectorXd& column_scale, double beta);
  ~SparseNormalCholesky();
  SparseNormalCholesky(const SparseNormalCholesky&) = delete;
  SparseNormalCholesky& operator=(const SparseNormalCholesky&) = delete;

  int size() const { return n_; }
  // ((J D)^T (J D) + beta I)^{-1} B.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& B) const;

  const internal::CholmodFactor& cholmod() const { return *cholmod_; }

 private:
  SparseNormalCholesky() = default;
  std::unique_ptr<internal::CholmodFactor> cholmod_;
  int n_ = 0;
};

}  // namespace obslam

#endif  // OBSLAM_SOLVER_SPARSE_NORMAL_CHOLESKY_H_
