#include "obslam/diagnostics/jacobian_null_space.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <Eigen/SparseCore>

#include "obslam/core/gaussian_noise.h"
#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/subspace.h"
#include "shifted_qr.h"

namespace obslam {

namespace {

using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

Eigen::Map<const RowMajorSparse> AsSparse(const ceres::CRSMatrix& J) {
  return {J.num_rows, J.num_cols, static_cast<Eigen::Index>(J.values.size()), J.rows.data(), J.cols.data(),
          J.values.data()};
}

// J D with D = diag(1 / |column|) (1 for empty columns), and D.
ceres::CRSMatrix ScaleColumns(const ceres::CRSMatrix& J, Eigen::VectorXd* d) {
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(J.num_cols);
  for (std::size_t i = 0; i < J.values.size(); ++i) sq[J.cols[i]] += J.values[i] * J.values[i];
  *d = Eigen::VectorXd::Ones(J.num_cols);
  for (int j = 0; j < J.num_cols; ++j) {
    if (sq[j] > 0.0) (*d)[j] = 1.0 / std::sqrt(sq[j]);
  }
  ceres::CRSMatrix Js = J;
  for (std::size_t i = 0; i < Js.values.size(); ++i) Js.values[i] *= (*d)[Js.cols[i]];
  return Js;
}

Eigen::MatrixXd RandomBlock(int rows, int cols, GaussianNoise* noise) {
  Eigen::MatrixXd X(rows, cols);
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    for (Eigen::Index i = 0; i < X.rows(); ++i) X(i, j) = noise->Standard();
  }
  return X;
}

Eigen::MatrixXd Orthonormalize(const Eigen::MatrixXd& X) { return OrthonormalBasis(X); }

// sigma_max(J) by power iteration on J^T J.
double LargestSingularValue(const Eigen::Map<const RowMajorSparse>& J, GaussianNoise* noise) {
  Eigen::VectorXd x = RandomBlock(static_cast<int>(J.cols()), 1, noise).col(0).normalized();
  double sigma = 0.0;
  for (int it = 0; it < 200; ++it) {
    const Eigen::VectorXd y = J.transpose() * (J * x);
    const double next = std::sqrt(y.norm());
    if (!(next > 0.0)) return 0.0;
    x = y / y.norm();
    if (std::abs(next - sigma) <= 1e-6 * next) return next;
    sigma = next;
  }
  return sigma;
}

JacobianNullSpace Dense(const ceres::CRSMatrix& J, const NullSpaceOptions& options) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int i = J.rows[static_cast<std::size_t>(r)]; i < J.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      D(r, J.cols[static_cast<std::size_t>(i)]) = J.values[static_cast<std::size_t>(i)];
    }
  }
  const RankResult rank = ComputeNumericalRank(D, RankOptions{options.relative_tolerance, options.min_gap});
  JacobianNullSpace out;
  out.method = NullSpaceMethod::kDense;
  out.basis = rank.null_space;
  out.weak = rank.weak_space;
  out.weak_singular_values = rank.singular_values.segment(rank.rank - rank.weak, rank.weak);
  out.sigma_max = rank.singular_values.size() > 0 ? rank.singular_values[0] : 0.0;
  out.tolerance = rank.tolerance;
  out.smallest_singular_values = rank.singular_values.reverse();
  out.gap = rank.nullity() == 0 ? std::numeric_limits<double>::infinity() : rank.gap;
  const Eigen::VectorXd d = UnitColumnScales(D);
  for (Eigen::Index c = 0; c < out.basis.cols(); ++c) {
    // The residual of the scaled direction d^{-1} n, normalised.
    const Eigen::VectorXd ns = (out.basis.col(c).array() / d.array()).matrix().normalized();
    const double r = (D * d.asDiagonal() * ns).norm();
    out.max_residual = std::max(out.max_residual, out.sigma_max > 0.0 ? r / out.sigma_max : 0.0);
  }
  return out;
}

StatusOr<JacobianNullSpace> Sparse(const ceres::CRSMatrix& J, const NullSpaceOptions& options) {
  JacobianNullSpace out;
  out.method = NullSpaceMethod::kSparse;
  Eigen::VectorXd d;
  const ceres::CRSMatrix Js_crs = ScaleColumns(J, &d);
  const Eigen::Map<const RowMajorSparse> Js = AsSparse(Js_crs);
  const int n = J.num_cols;
  GaussianNoise noise(options.seed);
  out.sigma_max = LargestSingularValue(Js, &noise);
  if (!(out.sigma_max > 0.0)) {
    out.basis = Eigen::MatrixXd::Identity(n, n);
    out.gap = std::numeric_limits<double>::infinity();
    return out;
  }
  out.tolerance = options.relative_tolerance * out.sigma_max;

  StatusOr<std::unique_ptr<internal::ShiftedQr>> factor =
      internal::ShiftedQr::Factor(Js_crs, std::sqrt(options.shift) * out.sigma_max);
  if (!factor.ok()) return Status::Error("null space: " + factor.status().message());

  int b = std::min(n, options.initial_block);
  Eigen::MatrixXd X = Orthonormalize(RandomBlock(n, b, &noise));
  Eigen::MatrixXd previous(n, 0);
  double previous_smallest = -1.0;
  double previous_change = -1.0;
  int stalled = 0;
  Eigen::VectorXd ritz_values;
  Eigen::MatrixXd ritz_vectors;
  int null_count = 0;
  bool converged = false;
  for (out.iterations = 1; out.iterations <= options.max_iterations; ++out.iterations) {
    X = Orthonormalize(factor.value()->Solve(X));
    // Rayleigh-Ritz on J_s: the SVD of J_s X.
    // With fewer rows than the block (m < b) W is wide: the full V holds its
    // null space too (those singular values are zero).
    const Eigen::MatrixXd W = Js * X;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeFullV);
    Eigen::VectorXd s = Eigen::VectorXd::Zero(b);
    s.head(svd.singularValues().size()) = svd.singularValues();
    const Eigen::MatrixXd& V = svd.matrixV();
    ritz_values = s.reverse();                    // ascending
    ritz_vectors = (X * V).rowwise().reverse();  // matching columns
    null_count = 0;
    while (null_count < b && ritz_values[null_count] <= out.tolerance) ++null_count;
    if (b - null_count < options.guard && b < n) {
      // Too few directions above the tolerance to separate the null space:
      // grow; a block as large as the space is the dense SVD's job (exact,
      // and cheaper at that size).
      const int grown = std::min(n, 2 * b);
      if (grown == n) return Dense(J, options);
      Eigen::MatrixXd Xg(n, grown);
      Xg << ritz_vectors, RandomBlock(n, grown - b, &noise);
      X = Orthonormalize(Xg);
      b = grown;
      previous.resize(n, 0);
      previous_smallest = -1.0;
      previous_change = -1.0;
      continue;
    }
    const Eigen::MatrixXd current = ritz_vectors.leftCols(null_count);
    const double smallest = ritz_values[null_count < b ? null_count : b - 1];
    if (current.cols() == previous.cols()) {
      const double change = null_count == 0 ? 0.0 : MaxPrincipalAngle(current, previous);
      const bool next_settled = std::abs(smallest - previous_smallest) <= 1e-6 * smallest;
      // Settled, or no longer improving below the stagnation level: the
      // rounding floor of the solves has been reached.
      stalled = change < options.stagnation_rad && previous_change >= 0.0 && change > 0.5 * previous_change
                    ? stalled + 1
                    : 0;
      out.last_change_rad = change;
      previous_change = change;
      if ((change < options.convergence_rad || stalled >= 3) && next_settled) {
        converged = true;
        break;
      }
    }
    previous = current;
    previous_smallest = smallest;
    X = ritz_vectors;
  }
  out.iterations = std::min(out.iterations, options.max_iterations);
  out.block = b;
  out.smallest_singular_values = ritz_values;
  const NullSplit split = SplitAtGap(ritz_values, out.tolerance, options.min_gap);
  out.gap = split.gap;
  const Eigen::MatrixXd Ns = ritz_vectors.leftCols(split.null);
  out.weak = (d.asDiagonal() * ritz_vectors.middleCols(split.null, split.weak)).colwise().normalized();
  out.weak_singular_values = ritz_values.segment(split.null, split.weak);
  for (Eigen::Index c = 0; c < Ns.cols(); ++c) {
    out.max_residual = std::max(out.max_residual, (Js * Ns.col(c)).norm() / out.sigma_max);
  }
  out.basis = OrthonormalBasis(d.asDiagonal() * Ns);
  if (!converged) {
    return Status::Error("null space: subspace iteration did not converge in " +
                         std::to_string(options.max_iterations) + " iterations");
  }
  return out;
}

}  // namespace

std::string ToString(NullSpaceMethod method) {
  switch (method) {
    case NullSpaceMethod::kAuto:
      return "auto";
    case NullSpaceMethod::kDense:
      return "dense";
    case NullSpaceMethod::kSparse:
      return "sparse";
  }
  return "?";
}

namespace {

// J without its all-zero columns, and the kept columns' original indices.
ceres::CRSMatrix WithoutZeroColumns(const ceres::CRSMatrix& J, std::vector<int>* kept, std::vector<int>* zero) {
  std::vector<char> used(static_cast<std::size_t>(J.num_cols), 0);
  for (std::size_t i = 0; i < J.values.size(); ++i) {
    if (J.values[i] != 0.0) used[static_cast<std::size_t>(J.cols[i])] = 1;
  }
  std::vector<int> index(static_cast<std::size_t>(J.num_cols), -1);
  for (int c = 0; c < J.num_cols; ++c) {
    if (used[static_cast<std::size_t>(c)]) {
      index[static_cast<std::size_t>(c)] = static_cast<int>(kept->size());
      kept->push_back(c);
    } else {
      zero->push_back(c);
    }
  }
  ceres::CRSMatrix R;
  R.num_rows = J.num_rows;
  R.num_cols = static_cast<int>(kept->size());
  std::size_t entries = 0;
  for (int c : J.cols) entries += index[static_cast<std::size_t>(c)] >= 0 ? 1 : 0;
  R.rows.reserve(static_cast<std::size_t>(J.num_rows) + 1);
  R.cols.reserve(entries);
  R.values.reserve(entries);
  R.rows.assign(1, 0);
  std::vector<std::pair<int, double>> row;
  for (int r = 0; r < J.num_rows; ++r) {
    row.clear();
    for (int i = J.rows[static_cast<std::size_t>(r)]; i < J.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      const int c = index[static_cast<std::size_t>(J.cols[static_cast<std::size_t>(i)])];
      if (c >= 0) row.emplace_back(c, J.values[static_cast<std::size_t>(i)]);
    }
    std::sort(row.begin(), row.end());  // Eigen's compressed rows are sorted; a CRSMatrix's need not be
    for (const auto& [c, v] : row) {
      R.cols.push_back(c);
      R.values.push_back(v);
    }
    R.rows.push_back(static_cast<int>(R.cols.size()));
  }
  return R;
}

// Rows of X (kept columns) placed back among all n columns.
Eigen::MatrixXd Scatter(const Eigen::MatrixXd& X, const std::vector<int>& kept, int n) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, X.cols());
  for (std::size_t i = 0; i < kept.size(); ++i) out.row(kept[i]) = X.row(static_cast<Eigen::Index>(i));
  return out;
}

}  // namespace

StatusOr<JacobianNullSpace> ComputeJacobianNullSpace(const ceres::CRSMatrix& J, const NullSpaceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  for (double v : J.values) {
    if (!std::isfinite(v)) return Status::Error("the Jacobian has non-finite entries");
  }
  // All-zero columns (a landmark nothing observes) are null directions known
  // in closed form: deflated before any factorisation or iteration.
  std::vector<int> kept, zero;
  const ceres::CRSMatrix Jr = WithoutZeroColumns(J, &kept, &zero);
  NullSpaceMethod method = options.method;
  if (method == NullSpaceMethod::kAuto) {
    const double entries = static_cast<double>(Jr.num_rows) * Jr.num_cols;
    method = Jr.num_cols <= options.dense_max_columns && entries <= options.dense_max_entries
                 ? NullSpaceMethod::kDense
                 : NullSpaceMethod::kSparse;
  }
  JacobianNullSpace result;
  if (Jr.num_cols > 0) {
    StatusOr<JacobianNullSpace> out =
        method == NullSpaceMethod::kDense ? StatusOr<JacobianNullSpace>(Dense(Jr, options)) : Sparse(Jr, options);
    if (!out.ok()) return out;
    result = std::move(out).value();
  } else {
    result.method = method;
    result.basis = Eigen::MatrixXd(0, 0);
    result.weak = Eigen::MatrixXd(0, 0);
    result.gap = std::numeric_limits<double>::infinity();
  }
  const int n = J.num_cols;
  const Eigen::Index z = static_cast<Eigen::Index>(zero.size());
  Eigen::MatrixXd basis(n, result.basis.cols() + z);
  basis << Scatter(result.basis, kept, n), Eigen::MatrixXd::Zero(n, z);
  for (Eigen::Index i = 0; i < z; ++i) basis(zero[static_cast<std::size_t>(i)], result.basis.cols() + i) = 1.0;
  result.basis = std::move(basis);
  result.weak = Scatter(result.weak, kept, n);
  Eigen::VectorXd smallest(z + result.smallest_singular_values.size());
  smallest << Eigen::VectorXd::Zero(z), result.smallest_singular_values;
  result.smallest_singular_values = smallest;
  if (z > 0 && result.basis.cols() == z) result.gap = std::numeric_limits<double>::infinity();
  result.deflated = static_cast<int>(z);
  result.rows = J.num_rows;
  result.columns = n;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace obslam
