#include "selected_inverse.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "cholmod_factor.h"
#include <glog/logging.h>

namespace obslam::internal {

namespace {
using ColMajorMap = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstColMajorMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
}  // namespace

SelectedInverse::~SelectedInverse() = default;

StatusOr<std::unique_ptr<SelectedInverse>> SelectedInverse::Compute(const ceres::CRSMatrix& J, double beta) {
  std::unique_ptr<SelectedInverse> inv(new SelectedInverse());
  // Unit columns: A_s = D A D with D = diag(1 / |J e_j|).
  Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(J.num_cols);
  for (std::size_t i = 0; i < J.values.size(); ++i) norm2[J.cols[i]] += J.values[i] * J.values[i];
  inv->scale_ = norm2.unaryExpr([](double v) { return v > 0.0 ? 1.0 / std::sqrt(v) : 1.0; });
  StatusOr<std::unique_ptr<SparseNormalCholesky>> factor = SparseNormalCholesky::Factor(J, inv->scale_, beta);
  if (!factor.ok()) return factor.status();
  inv->factor_ = std::move(factor).value();
  inv->n_ = J.num_cols;
  const CholmodFactor& ch = inv->factor_->cholmod();
  inv->iperm_.assign(static_cast<std::size_t>(inv->n_), 0);
  for (int k = 0; k < inv->n_; ++k) inv->iperm_[static_cast<std::size_t>(ch.perm()[k])] = k;
  inv->col_super_.assign(static_cast<std::size_t>(inv->n_), 0);
  for (std::size_t sn = 0; sn < ch.L->nsuper; ++sn) {
    for (int k = ch.super()[sn]; k < ch.super()[sn + 1]; ++k) inv->col_super_[static_cast<std::size_t>(k)] = static_cast<int>(sn);
  }
  return inv;
}

StatusOr<std::unique_ptr<SelectedInverse>> SelectedInverse::ComputeWithSmallestShift(const ceres::CRSMatrix& J,
                                                                                   double* shift) {
  *shift = 0.0;
  StatusOr<std::unique_ptr<SelectedInverse>> inverse = Compute(J);
  for (double beta : {1e-15, 1e-14, 1e-13, 1e-12}) {
    if (inverse.ok()) break;
    inverse = Compute(J, beta);
    *shift = beta;
  }
  return inverse;
}

void SelectedInverse::Invert() const {
  if (inverted_) return;
  inverted_ = true;
  const CholmodFactor& ch = factor_->cholmod();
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

Eigen::MatrixXd SelectedInverse::Block(const std::vector<int>& idx) const {
  Invert();
  const CholmodFactor& ch = factor_->cholmod();
  const auto k = static_cast<Eigen::Index>(idx.size());
  std::vector<std::pair<int, Eigen::Index>> by_permuted;  // (permuted column, position in idx)
  for (Eigen::Index a = 0; a < k; ++a) by_permuted.emplace_back(iperm_[static_cast<std::size_t>(idx[a])], a);
  std::sort(by_permuted.begin(), by_permuted.end());
  Eigen::MatrixXd out(k, k);
  // Column pc of Z holds, in its supernode, the rows at and below pc in
  // ascending order, pc itself at offset pc - super[sn]: the larger permuted
  // indices are found by one forward search each.
  for (std::size_t j = 0; j < by_permuted.size(); ++j) {
    const auto [pc, b] = by_permuted[j];
    const int sn = col_super_[static_cast<std::size_t>(pc)];
    const int* rows = ch.s() + ch.pi()[sn];
    const int nrows = ch.pi()[sn + 1] - ch.pi()[sn];
    const double* z = z_.data() + ch.px()[sn] + (pc - ch.super()[sn]) * nrows;
    const int* at = rows + (pc - ch.super()[sn]);
    for (std::size_t i = j; i < by_permuted.size(); ++i) {
      const auto [pr, a] = by_permuted[i];
      at = std::lower_bound(at, rows + nrows, pr);
      CHECK(at != rows + nrows && *at == pr) << "covariance entry (" << pr << ", " << pc
                                             << ") outside the pattern of the factor";
      out(a, b) = out(b, a) = scale_[idx[a]] * z[at - rows] * scale_[idx[b]];
    }
  }
  return out;
}

double SelectedInverse::TraceProduct(const UpperTriangleCsc& B) const {
  CHECK_EQ(B.n, n_);
  Invert();
  const CholmodFactor& ch = factor_->cholmod();
  double trace = 0.0;
  for (int c = 0; c < B.n; ++c) {
    for (int k = B.p[c]; k < B.p[c + 1]; ++k) {
      const int r = B.i[k];
      // Z's entry (r, c) lies in the column of the smaller permuted index.
      const auto [lo, hi] = std::minmax(iperm_[static_cast<std::size_t>(r)], iperm_[static_cast<std::size_t>(c)]);
      const int sn = col_super_[static_cast<std::size_t>(lo)];
      const int* rows = ch.s() + ch.pi()[sn];
      const int nrows = ch.pi()[sn + 1] - ch.pi()[sn];
      const int* at = std::lower_bound(rows + (lo - ch.super()[sn]), rows + nrows, hi);
      CHECK(at != rows + nrows && *at == hi) << "entry (" << r << ", " << c << ") outside the pattern of the factor";
      const double z = z_[static_cast<std::size_t>(ch.px()[sn] + (lo - ch.super()[sn]) * nrows + (at - rows))];
      trace += (r == c ? 1.0 : 2.0) * scale_[r] * z * scale_[c] * B.x[static_cast<std::size_t>(k)];
    }
  }
  return trace;
}

Eigen::MatrixXd SelectedInverse::Solve(const Eigen::MatrixXd& B) const {
  return scale_.asDiagonal() * factor_->Solve(scale_.asDiagonal() * B);
}

}  // namespace obslam::internal
