#include "obslam/solver/sparse_normal_cholesky.h"

#include <vector>

#include <glog/logging.h>

#include "cholmod_factor.h"
#include "normal_matrix.h"

namespace obslam {

SparseNormalCholesky::~SparseNormalCholesky() = default;

StatusOr<std::unique_ptr<SparseNormalCholesky>> SparseNormalCholesky::Factor(const ceres::CRSMatrix& J,
                                                                             const Eigen::VectorXd& column_scale,
                                                                             double beta) {
  CHECK_EQ(column_scale.size(), J.num_cols);
  std::unique_ptr<SparseNormalCholesky> f(new SparseNormalCholesky());
  f->cholmod_ = std::make_unique<internal::CholmodFactor>();
  cholmod_common& c = f->cholmod_->common;
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.final_ll = 1;
  c.print = 0;
  f->n_ = J.num_cols;

  internal::UpperTriangleCsc A = internal::NormalMatrix(J, column_scale);
  cholmod_sparse At{};  // a view of A, which CHOLMOD reads in place
  At.nrow = At.ncol = static_cast<std::size_t>(A.n);
  At.nzmax = A.x.size();
  At.p = A.p.data();
  At.i = A.i.data();
  At.x = A.x.data();
  At.stype = 1;  // the upper triangle
  At.itype = CHOLMOD_INT;
  At.xtype = CHOLMOD_REAL;
  At.dtype = CHOLMOD_DOUBLE;
  At.sorted = 1;
  At.packed = 1;

  cholmod_factor* L = cholmod_analyze(&At, &c);
  if (L == nullptr) return Status::Error("sparse Cholesky: symbolic analysis failed");
  f->cholmod_->L = L;
  double shift[2] = {beta, 0.0};
  cholmod_factorize_p(&At, shift, nullptr, 0, L, &c);
  if (c.status == CHOLMOD_NOT_POSDEF || L->minor < L->n) {
    return Status::Error("the information matrix is singular at parameter " +
                         std::to_string(f->cholmod_->perm()[L->minor]) + " (a direction no factor fixes)");
  }
  if (c.status != CHOLMOD_OK || !L->is_super) return Status::Error("sparse Cholesky: factorization failed");
  return f;
}

Eigen::MatrixXd SparseNormalCholesky::Solve(const Eigen::MatrixXd& B) const {
  CHECK_EQ(B.rows(), n_);
  cholmod_common& c = cholmod_->common;
  cholmod_dense* b = cholmod_allocate_dense(static_cast<std::size_t>(n_), static_cast<std::size_t>(B.cols()),
                                            static_cast<std::size_t>(n_), CHOLMOD_REAL, &c);
  Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(b->x), n_, B.cols()) = B;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, cholmod_->L, b, &c);
  Eigen::MatrixXd out = Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(x->x), n_, B.cols());
  cholmod_free_dense(&b, &c);
  cholmod_free_dense(&x, &c);
  return out;
}

}  // namespace obslam
