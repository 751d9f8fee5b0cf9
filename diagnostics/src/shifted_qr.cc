#include "shifted_qr.h"

#include <numeric>

#include <suitesparse/SuiteSparseQR.hpp>

namespace obslam::internal {

StatusOr<std::unique_ptr<ShiftedQr>> ShiftedQr::Factor(const ceres::CRSMatrix& J, double sqrt_beta) {
  const long m = J.num_rows;
  const long n = J.num_cols;
  // [J; sqrt(beta) I] in compressed columns (J's rows are its columns' entries).
  std::vector<long> p(static_cast<std::size_t>(n) + 1, 0);
  for (int c : J.cols) ++p[static_cast<std::size_t>(c) + 1];
  for (long j = 0; j < n; ++j) p[static_cast<std::size_t>(j) + 1] += p[static_cast<std::size_t>(j)] + 1;
  std::vector<long> i(static_cast<std::size_t>(p.back()));
  std::vector<double> x(static_cast<std::size_t>(p.back()));
  std::vector<long> next(p.begin(), p.end() - 1);
  for (long r = 0; r < m; ++r) {
    for (int k = J.rows[static_cast<std::size_t>(r)]; k < J.rows[static_cast<std::size_t>(r) + 1]; ++k) {
      const long at = next[static_cast<std::size_t>(J.cols[static_cast<std::size_t>(k)])]++;
      i[static_cast<std::size_t>(at)] = r;
      x[static_cast<std::size_t>(at)] = J.values[static_cast<std::size_t>(k)];
    }
  }
  for (long j = 0; j < n; ++j) {
    const long at = next[static_cast<std::size_t>(j)]++;
    i[static_cast<std::size_t>(at)] = m + j;
    x[static_cast<std::size_t>(at)] = sqrt_beta;
  }
  cholmod_sparse A{};
  A.nrow = static_cast<std::size_t>(m + n);
  A.ncol = static_cast<std::size_t>(n);
  A.nzmax = x.size();
  A.p = p.data();
  A.i = i.data();
  A.x = x.data();
  A.stype = 0;
  A.itype = CHOLMOD_LONG;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;

  std::unique_ptr<ShiftedQr> f(new ShiftedQr());
  SuiteSparse_long* E = nullptr;
  // No rank detection: the shift makes the matrix full rank by construction.
  // The fill-reducing ordering: the best of COLAMD, AMD and METIS for this
  // pattern (the default takes COLAMD whenever m <= 2 n after pruning
  // singletons, as here). Landmarks seen by hundreds of keyframes fill far
  // less under METIS; sparse corridors favour COLAMD slightly (README).
  SuiteSparseQR<double>(SPQR_ORDERING_BEST, SPQR_NO_TOL, n, &A, &f->R_, &E, &f->common_);
  if (f->R_ == nullptr || f->common_.status != CHOLMOD_OK || static_cast<long>(f->R_->nrow) != n) {
    if (E != nullptr) cholmod_l_free(static_cast<std::size_t>(n), sizeof(SuiteSparse_long), E, &f->common_);
    return Status::Error("sparse QR: factorization failed (CHOLMOD status " + std::to_string(f->common_.status) +
                         ")");
  }
  f->E_.resize(static_cast<std::size_t>(n));
  if (E != nullptr) {
    std::copy(E, E + n, f->E_.begin());
    cholmod_l_free(static_cast<std::size_t>(n), sizeof(SuiteSparse_long), E, &f->common_);
  } else {
    std::iota(f->E_.begin(), f->E_.end(), 0L);
  }
  return f;
}

ShiftedQr::ShiftedQr() {
  cholmod_l_start(&common_);
  common_.print = 0;
}

ShiftedQr::~ShiftedQr() {
  if (R_ != nullptr) cholmod_l_free_sparse(&R_, &common_);
  cholmod_l_finish(&common_);
}

ShiftedQr::SparseMap ShiftedQr::R() const {
  const long n = static_cast<long>(R_->ncol);
  return SparseMap(n, n, static_cast<const long*>(R_->p)[n], static_cast<const long*>(R_->p),
                   static_cast<const long*>(R_->i), static_cast<const double*>(R_->x));
}

Eigen::MatrixXd ShiftedQr::Solve(const Eigen::MatrixXd& X) const {
  // (J^T J + beta I)^{-1} = E R^{-1} R^{-T} E^T.
  Eigen::MatrixXd Y(X.rows(), X.cols());
  for (std::size_t k = 0; k < E_.size(); ++k) Y.row(static_cast<Eigen::Index>(k)) = X.row(E_[k]);
  const SparseMap R = this->R();
  R.transpose().triangularView<Eigen::Lower>().solveInPlace(Y);
  R.triangularView<Eigen::Upper>().solveInPlace(Y);
  Eigen::MatrixXd out(X.rows(), X.cols());
  for (std::size_t k = 0; k < E_.size(); ++k) out.row(E_[k]) = Y.row(static_cast<Eigen::Index>(k));
  return out;
}

}  // namespace obslam::internal
