#include "obslam/diagnostics/numerical_rank.h"

#include <algorithm>
#include <limits>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "lapack_svd.h"
#include "obslam/diagnostics/subspace.h"

namespace obslam {

Eigen::VectorXd UnitColumnScales(const Eigen::MatrixXd& Q) {
  Eigen::VectorXd d(Q.cols());
  for (Eigen::Index j = 0; j < Q.cols(); ++j) {
    const double n = Q.col(j).norm();
    d[j] = n > 0.0 ? 1.0 / n : 1.0;
  }
  return d;
}

NullSplit SplitAtGap(const Eigen::VectorXd& s, double tolerance, double min_gap) {
  NullSplit split;
  int below = 0;
  while (below < s.size() && s[below] <= tolerance) ++below;
  const auto next = [&](int k) {
    return k < s.size() ? s[k] : std::numeric_limits<double>::infinity();
  };
  // The largest k <= below with a gap above s_{k-1}.
  for (int k = below; k >= 1; --k) {
    const double above = next(k);
    if (s[k - 1] == 0.0 ? above > 0.0 : above >= min_gap * s[k - 1]) {
      split.null = k;
      split.gap = s[k - 1] > 0.0 ? above / s[k - 1] : std::numeric_limits<double>::infinity();
      break;
    }
  }
  split.weak = below - split.null;
  return split;
}

ToleranceSplit SplitNullAbove(const Eigen::VectorXd& s, int nullity, int extra, double min_gap) {
  ToleranceSplit split;
  const int k = nullity - extra;
  if (extra < 1 || k < 1 || nullity > s.size()) return split;
  const double below = std::max(s[k - 1], std::numeric_limits<double>::epsilon());
  split.found = s[k] >= min_gap * below;
  if (!split.found) return split;
  split.gap = s[k] / below;
  split.values = s.segment(k, extra);
  return split;
}

RankDecision DecideRank(const Eigen::VectorXd& s, const RankOptions& options) {
  RankDecision decision;
  if (s.size() == 0) return decision;
  decision.tolerance = options.relative_tolerance * s[0];
  const NullSplit split = SplitAtGap(s.reverse(), decision.tolerance, options.min_gap);
  decision.rank = static_cast<int>(s.size()) - split.null;
  decision.weak = split.weak;
  if (decision.rank == 0) {
    decision.gap = 0.0;
  } else if (decision.rank < s.size() && s[decision.rank] > 0.0) {
    decision.gap = s[decision.rank - 1] / s[decision.rank];
  }
  return decision;
}

Eigen::MatrixXd OrthonormalBasis(const Eigen::MatrixXd& A) {
  if (A.cols() == 0) return Eigen::MatrixXd(A.rows(), 0);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  return qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), A.cols());
}

Eigen::MatrixXd RankResult::NullBasis() const {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(columns, nullity());
  N.leftCols(null_space.cols()) = null_space;
  for (std::size_t i = 0; i < null_axes.size(); ++i) {
    N(null_axes[i], null_space.cols() + static_cast<Eigen::Index>(i)) = 1.0;
  }
  return N;
}

// Shared axes are in both null spaces, orthogonal to both dense parts: the
// other principal angles are those between the rest.
double MaxNullSpaceAngle(const RankResult& a, const RankResult& b) {
  if (a.null_axes == b.null_axes) return MaxPrincipalAngle(a.null_space, b.null_space);
  return MaxPrincipalAngle(a.NullBasis(), b.NullBasis());
}

RankResult ComputeNumericalRank(const Eigen::MatrixXd& Q, const RankOptions& options) {
  RankResult result;
  result.columns = static_cast<int>(Q.cols());
  if (Q.rows() == 0 || Q.cols() == 0) {
    // No rows (a segment that sees nothing): every column is null.
    result.singular_values = Eigen::VectorXd::Zero(Q.cols());
    result.gap = 0.0;
    result.null_space = Eigen::MatrixXd::Identity(Q.cols(), Q.cols());
    result.weak_space = Eigen::MatrixXd(Q.cols(), 0);
    return result;
  }
  const Eigen::VectorXd d = UnitColumnScales(Q);
  const Eigen::MatrixXd Qs = Q * d.asDiagonal();

  // The SVD of a tall matrix through its R factor: Q_s = Qr R, sigma(Q_s) = sigma(R).
  Eigen::MatrixXd R;
  if (Qs.rows() > Qs.cols()) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(Qs);
    R = qr.matrixQR().topRows(Qs.cols()).triangularView<Eigen::Upper>();
  } else {
    R = Qs;
  }
  // LAPACK's SVD (lapack_svd.h), checked: when a singular pair does not
  // hold, | |R v_i| - sigma_i | > 1e-10 sigma_max, or LAPACK fails, one-sided
  // Jacobi (slower, accurate) decides instead.
  Eigen::VectorXd sigma;
  Eigen::MatrixXd V;
  const auto consistent = [&R](const Eigen::VectorXd& s, const Eigen::MatrixXd& W) {
    if (!s.allFinite() || !W.allFinite()) return false;
    const Eigen::VectorXd norms = (R * W.leftCols(s.size())).colwise().norm();
    const double top = s.size() > 0 ? s[0] : 0.0;
    return ((norms - s).cwiseAbs().array() <= 1e-10 * top).all();
  };
  if (!internal::LapackSvd(R, &sigma, &V) || !consistent(sigma, V)) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeFullV);
    sigma = svd.singularValues();
    V = svd.matrixV();
  }
  Eigen::VectorXd s = Eigen::VectorXd::Zero(Q.cols());
  s.head(sigma.size()) = sigma;
  result.singular_values = s;

  const RankDecision decision = DecideRank(s, options);
  result.rank = decision.rank;
  result.weak = decision.weak;
  result.tolerance = decision.tolerance;
  result.gap = decision.gap;
  const Eigen::MatrixXd V_null = V.rightCols(result.nullity());
  result.null_space = OrthonormalBasis(d.asDiagonal() * V_null);
  const Eigen::MatrixXd V_weak = V.middleCols(result.rank - result.weak, result.weak);
  result.weak_space = (d.asDiagonal() * V_weak).colwise().normalized();
  return result;
}

}  // namespace obslam
