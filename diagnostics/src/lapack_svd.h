#ifndef OBSLAM_DIAGNOSTICS_SRC_LAPACK_SVD_H_
#define OBSLAM_DIAGNOSTICS_SRC_LAPACK_SVD_H_

// The SVD A = U diag(sigma) V^T of a dense matrix by LAPACK: dgesdd (divide
// and conquer), or dgesvd (QR iteration) when dgesdd does not converge.
// Eigen 3.4.0's own divide and conquer (BDCSVD) is not used: on rank-deficient
// Jacobians with several exact zero singular values it returned NaN, wrong
// right singular vectors, or read out of bounds (perturbCol0, under ASan).

#include <Eigen/Core>

namespace obslam::internal {

// sigma: the min(m, n) singular values, descending; V: all n right singular
// vectors (n x n). False when LAPACK fails (non-finite input, no convergence).
bool LapackSvd(const Eigen::MatrixXd& A, Eigen::VectorXd* sigma, Eigen::MatrixXd* V);

}  // namespace obslam::internal

#endif  // OBSLAM_DIAGNOSTICS_SRC_LAPACK_SVD_H_
