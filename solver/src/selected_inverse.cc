#include "selected_inverse.h"

#include <algorithm>

#include <suitesparse/cholmod.h>
#include <glog/logging.h>

namespace obslam::internal {

namespace {
using ColMajorMap = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstColMajorMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
}  // namespace

struct SelectedInverse::Cholmod {
  cholmod_common common;
  cholmod_factor* L = nullptr;
  Cholmod() { cholmod_start(&common); }
  ~Cholmod() {
    if (L != nullptr) cholmod_free_factor(&L, &common);
    cholmod_finish(&common);
  }
  const int* super() const { return static_cast<const int*>(L->super); }
  const int* pi() const { return static_cast<const int*>(L->pi); }
  const int* px() const { return static_cast<const int*>(L->px); }
  const int* s() const { return static_cast<const int*>(L->s); }
  const double* x() const { return static_cast<const double*>(L->x); }
};

SelectedInverse::~SelectedInverse() = default;

StatusOr<std::unique_ptr<SelectedInverse>> SelectedInverse::Compute(const ceres::CRSMatrix& J) {
  std::unique_ptr<SelectedInverse> inv(new SelectedInverse());
  inv->cholmod_ = std::make_unique<Cholmod>();
  cholmod_common& c = inv->cholmod_->common;
  c.supernodal = CHOLMOD_SUPERNODAL;
  c.final_ll = 1;
  c.print = 0;
  inv->n_ = J.num_cols;

  // J's CRS arrays are J^T in compressed columns; CHOLMOD factors J^T (J^T)^T.
  std::vector<int> rows(J.rows.begin(), J.rows.end());
  std::vector<int> cols(J.cols.begin(), J.cols.end());
  std::vector<double> values(J.values.begin(), J.values.end());
  cholmod_sparse Jt{};
  Jt.nrow = static_cast<std::size_t>(J.num_cols);
  Jt.ncol = static_cast<std::size_t>(J.num_rows);
  Jt.nzmax = values.size();
  Jt.p = rows.data();
  Jt.i = cols.data();
  Jt.x = values.data();
  Jt.stype = 0;
  Jt.itype = CHOLMOD_INT;
  Jt.xtype = CHOLMOD_REAL;
  Jt.dtype = CHOLMOD_DOUBLE;
  Jt.sorted = 1;
  Jt.packed = 1;

  cholmod_factor* L = cholmod_analyze(&Jt, &c);
  if (L == nullptr) return Status::Error("covariance: symbolic analysis failed");
  inv->cholmod_->L = L;
  cholmod_factorize(&Jt, L, &c);
  if (c.status == CHOLMOD_NOT_POSDEF || L->minor < L->n) {
    const int* perm = static_cast<const int*>(L->Perm);
    return Status::Error("covariance: the information matrix is singular at parameter " +
                         std::to_string(perm[L->minor]) + " (a direction no factor fixes)");
  }
  if (c.status != CHOLMOD_OK || !L->is_super) return Status::Error("covariance: factorization failed");

  const int* perm = static_cast<const int*>(L->Perm);
  inv->iperm_.assign(static_cast<std::size_t>(inv->n_), 0);
  for (int k = 0; k < inv->n_; ++k) inv->iperm_[static_cast<std::size_t>(perm[k])] = k;
  inv->col_super_.assign(static_cast<std::size_t>(inv->n_), 0);
  const int* super = inv->cholmod_->super();
  for (std::size_t sn = 0; sn < L->nsuper; ++sn) {
    for (int k = super[sn]; k < super[sn + 1]; ++k) inv->col_super_[static_cast<std::size_t>(k)] = static_cast<int>(sn);
  }
  inv->Invert();
  return inv;
}

double SelectedInverse::Entry(int row, int col) const {
  const Cholmod& ch = *cholmod_;
  const int sn = col_super_[static_cast<std::size_t>(col)];
  const int* rows = ch.s() + ch.pi()[sn];
  const int nrows = ch.pi()[sn + 1] - ch.pi()[sn];
  const int* at = std::lower_bound(rows, rows + nrows, row);
  CHECK(at != rows + nrows && *at == row) << "covariance entry (" << row << ", " << col
                                          << ") outside the pattern of the factor";
  return z_[static_cast<std::size_t>(ch.px()[sn] + (col - ch.super()[sn]) * nrows + (at - rows))];
}

void SelectedInverse::Invert() {
  const Cholmod& ch = *cholmod_;
  const cholmod_factor* L = ch.L;
  z_.assign(L->xsize, 0.0);
  const int* super = ch.super();
  const int* pi = ch.pi();
  const int* px = ch.px();
  const int* s = ch.s();
  for (int sn = static_cast<int>(L->nsuper) - 1; sn >= 0; --sn) {
    const int k1 = super[sn];
    const int w = super[sn + 1] - k1;
    const int nrows = pi[sn + 1] - pi[sn];
    const int m = nrows - w;
    const ConstColMajorMap Ls(ch.x() + px[sn], nrows, w, Eigen::OuterStride<>(nrows));
    const Eigen::MatrixXd Ljj = Ls.topRows(w).triangularView<Eigen::Lower>();
    ColMajorMap Zs(z_.data() + px[sn], nrows, w, Eigen::OuterStride<>(nrows));
    // (L_JJ L_JJ^T)^{-1} = L_JJ^{-T} L_JJ^{-1}.
    Eigen::MatrixXd Ljj_inv = Eigen::MatrixXd::Identity(w, w);
    Ljj.triangularView<Eigen::Lower>().solveInPlace(Ljj_inv);
    Eigen::MatrixXd Zjj = Ljj_inv.transpose() * Ljj_inv;
    if (m > 0) {
      const int* R = s + pi[sn] + w;  // ancestor rows, ascending
      // Y = L_RJ L_JJ^{-1}.
      const Eigen::MatrixXd Y = Ls.bottomRows(m) * Ljj_inv;
      // Z_RR from the ancestors: column R[b] holds rows R[a] >= R[b].
      Eigen::MatrixXd Zrr(m, m);
      for (int b = 0; b < m; ++b) {
        const int col = R[b];
        const int tn = col_super_[static_cast<std::size_t>(col)];
        const int* rows_t = s + pi[tn];
        const int nrows_t = pi[tn + 1] - pi[tn];
        const double* zcol = z_.data() + px[tn] + (col - super[tn]) * nrows_t;
        int r = static_cast<int>(std::lower_bound(rows_t, rows_t + nrows_t, col) - rows_t);
        for (int a = b; a < m; ++a) {
          while (rows_t[r] < R[a]) ++r;
          DCHECK_EQ(rows_t[r], R[a]);
          Zrr(a, b) = Zrr(b, a) = zcol[r];
        }
      }
      const Eigen::MatrixXd Zrj = -Zrr * Y;
      Zjj -= Y.transpose() * Zrj;
      Zs.bottomRows(m) = Zrj;
    }
    Zs.topRows(w) = 0.5 * (Zjj + Zjj.transpose());
  }
}

Eigen::MatrixXd SelectedInverse::Block(const std::vector<int>& rows, const std::vector<int>& cols) const {
  Eigen::MatrixXd out(rows.size(), cols.size());
  for (std::size_t a = 0; a < rows.size(); ++a) {
    for (std::size_t b = 0; b < cols.size(); ++b) {
      const int pr = iperm_[static_cast<std::size_t>(rows[a])];
      const int pc = iperm_[static_cast<std::size_t>(cols[b])];
      out(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = Entry(std::max(pr, pc), std::min(pr, pc));
    }
  }
  return out;
}

Eigen::MatrixXd SelectedInverse::Solve(const Eigen::MatrixXd& B) const {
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

}  // namespace obslam::internal
