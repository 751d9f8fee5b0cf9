#ifndef OBSLAM_SOLVER_SRC_SELECTED_INVERSE_H_
#define OBSLAM_SOLVER_SRC_SELECTED_INVERSE_H_

// Entries of the inverse of the information matrix A = J^T J in the pattern of
// its Cholesky factor: the marginal covariances of a least-squares problem
// without ever forming the dense inverse.
//
// The columns of J are scaled to unit norm first (A_s = D A D, D diagonal),
// which keeps the factorization of the long flights' A, whose condition
// otherwise reaches 1/eps in the weakly fixed directions, positive; then
// A^{-1} = D A_s^{-1} D.
// CHOLMOD factors P A_s P^T = L L^T (supernodal, fill-reducing P). Z = A_s^{-1}
// is then computed supernode by supernode from the last (Takahashi, Fagan, Chen,
// 1973): for a supernode with columns J and row structure R below them,
//   Y    = L_RJ L_JJ^{-1}
//   Z_RJ = -Z_RR Y
//   Z_JJ = (L_JJ L_JJ^T)^{-1} - Y^T Z_RJ,
// where Z_RR (rows of ancestors, already known) lies in the pattern of L
// because R is a clique of the filled graph. The cost is that of the
// factorization, in dense blocks. Any two columns of one parameter block, or of
// two blocks coupled by a residual, are in the pattern.

#include <memory>
#include <vector>

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

#include "obslam/core/status.h"
#include "normal_matrix.h"
#include "obslam/solver/sparse_normal_cholesky.h"

namespace obslam::internal {

class SelectedInverse {
 public:
  // J: the Jacobian (rows = residuals, columns = the parameters); fails if
  // J^T J is not positive definite, naming the first failing column.
  // beta: a shift of the column-scaled A (A_s + beta I), 0 for none.
  static StatusOr<std::unique_ptr<SelectedInverse>> Compute(const ceres::CRSMatrix& J, double beta = 0.0);
  // Compute with the smallest shift beta in {0, 1e-15, ..., 1e-12} that
  // factors (long flights' weakest directions carry less information than
  // double precision resolves: marginal_covariance.h); *shift gets it.
  static StatusOr<std::unique_ptr<SelectedInverse>> ComputeWithSmallestShift(const ceres::CRSMatrix& J, double* shift);
  ~SelectedInverse();
  SelectedInverse(const SelectedInverse&) = delete;
  SelectedInverse& operator=(const SelectedInverse&) = delete;

  int size() const { return n_; }
  // The symmetric block A^{-1} restricted to idx x idx (column indices of J,
  // any order, repeats allowed), each entry looked up once; every pair of idx
  // must be in the pattern of the factor (see the header comment), else CHECK
  // fails.
  Eigen::MatrixXd Block(const std::vector<int>& idx) const;
  // A^{-1} B.
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& B) const;
  // tr(A^{-1} B) for a symmetric B given by its upper triangle, whose
  // entries lie in the pattern of the factor (a sum of the Gram matrices of
  // some of J's rows: normal_matrix.h), else CHECK fails.
  double TraceProduct(const UpperTriangleCsc& B) const;

 private:
  SelectedInverse() = default;
  // Z, on the first Block or TraceProduct: a caller that only solves with the factor (a
  // Gauss-Newton decrease) does not pay for it.
  void Invert() const;

  std::unique_ptr<SparseNormalCholesky> factor_;
  int n_ = 0;
  std::vector<int> iperm_;         // original column -> permuted index
  std::vector<int> col_super_;     // permuted column -> supernode
  mutable std::vector<double> z_;  // Z of the column-scaled A, in the layout of L->x (Invert)
  mutable bool inverted_ = false;
  Eigen::VectorXd scale_;          // D: A^{-1} = D Z D
};

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_SELECTED_INVERSE_H_
