// The null space of sparse Jacobians: the sparse path against the dense SVD,
// null vectors against the matrix, and the rank decisions at the edges.

#include "obslam/diagnostics/jacobian_null_space.h"

#include <algorithm>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/problem_jacobian.h"
#include "obslam/diagnostics/subspace.h"
#include "crs_matrix_utils.h"
#include "smoother_fixtures.h"

namespace obslam {
namespace {

using testing::ToCrs;
using testing::ToDense;

NullSpaceOptions Forced(NullSpaceMethod method) {
  NullSpaceOptions o;
  o.method = method;
  return o;
}

// A banded random matrix with columns of very different units and a planted
// null space: A = B (I - N N^T) for a random orthonormal N of dimension k.
Eigen::MatrixXd Planted(int rows, int cols, int k, std::uint32_t seed, Eigen::MatrixXd* N) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = std::max(0, r * cols / rows - 3); c < std::min(cols, r * cols / rows + 4); ++c) B(r, c) = g(rng);
  }
  Eigen::MatrixXd M(cols, k);
  for (int i = 0; i < cols; ++i) {
    for (int j = 0; j < k; ++j) M(i, j) = g(rng);
  }
  *N = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ() * Eigen::MatrixXd::Identity(cols, k);
  Eigen::MatrixXd A = B - (B * *N) * N->transpose();
  for (int c = 0; c < cols; ++c) A.col(c) *= std::pow(10.0, (c % 5) - 2);  // units
  // Null space of A D is D^{-1} N.
  Eigen::VectorXd d(cols);
  for (int c = 0; c < cols; ++c) d[c] = std::pow(10.0, -((c % 5) - 2));
  *N = OrthonormalBasis(d.asDiagonal() * *N);
  return A;
}

TEST(JacobianNullSpace, PlantedNullSpaceIsFoundByBothPaths) {
  Eigen::MatrixXd N;
  const Eigen::MatrixXd A = Planted(300, 120, 5, 7, &N);
  const ceres::CRSMatrix J = ToCrs(A);
  for (NullSpaceMethod method : {NullSpaceMethod::kDense, NullSpaceMethod::kSparse}) {
    const JacobianNullSpace n = ComputeJacobianNullSpace(J, Forced(method)).value();
    EXPECT_EQ(n.nullity(), 5) << ToString(method);
    EXPECT_LT(MaxPrincipalAngle(n.basis, N), 1e-9) << ToString(method);
    EXPECT_LT((A * n.basis).norm(), 1e-9 * A.norm()) << ToString(method);
    EXPECT_LT(n.max_residual, 1e-12) << ToString(method);
    EXPECT_GT(n.gap, 1e3) << ToString(method);
  }
}

// Column indices of a row in any order (Evaluate with a custom block
// order), and non-finite entries an error, not a NaN basis.
TEST(JacobianNullSpace, UnsortedRowsAndNonFiniteEntries) {
  Eigen::MatrixXd N;
  const Eigen::MatrixXd A = Planted(80, 30, 3, 11, &N);
  ceres::CRSMatrix J = ToCrs(A);
  for (int r = 0; r < J.num_rows; ++r) {
    std::reverse(J.cols.begin() + J.rows[r], J.cols.begin() + J.rows[r + 1]);
    std::reverse(J.values.begin() + J.rows[r], J.values.begin() + J.rows[r + 1]);
  }
  for (NullSpaceMethod method : {NullSpaceMethod::kDense, NullSpaceMethod::kSparse}) {
    const JacobianNullSpace n = ComputeJacobianNullSpace(J, Forced(method)).value();
    EXPECT_EQ(n.nullity(), 3) << ToString(method);
    EXPECT_LT(MaxPrincipalAngle(n.basis, N), 1e-9) << ToString(method);
  }
  J.values[7] = std::numeric_limits<double>::quiet_NaN();
  const StatusOr<JacobianNullSpace> bad = ComputeJacobianNullSpace(J);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "the Jacobian has non-finite entries");
}

TEST(JacobianNullSpace, FullRankAndEmptyColumns) {
  Eigen::MatrixXd N;
  Eigen::MatrixXd A = Planted(200, 60, 1, 3, &N);
  A -= (A * N) * N.transpose();  // still rank 59
  const Eigen::MatrixXd full = A + Eigen::MatrixXd(Eigen::MatrixXd::Identity(200, 60) * 1e-3);
  for (NullSpaceMethod method : {NullSpaceMethod::kDense, NullSpaceMethod::kSparse}) {
    EXPECT_EQ(ComputeJacobianNullSpace(ToCrs(full), Forced(method)).value().nullity(), 0) << ToString(method);
    // An all-zero column is a null direction of its own.
    Eigen::MatrixXd with_zero = Eigen::MatrixXd::Zero(200, 61);
    with_zero.leftCols(60) = full;
    const JacobianNullSpace n = ComputeJacobianNullSpace(ToCrs(with_zero), Forced(method)).value();
    ASSERT_EQ(n.nullity(), 1) << ToString(method);
    EXPECT_NEAR(std::abs(n.basis(60, 0)), 1.0, 1e-12) << ToString(method);
    EXPECT_EQ(n.deflated, 1) << ToString(method);
  }
}

TEST(JacobianNullSpace, ZeroColumnsAreDeflatedNextToAPlantedNullSpace) {
  // Columns 5, 17, 18, 40 empty, between the columns of a planted null space.
  Eigen::MatrixXd N;
  const Eigen::MatrixXd A = Planted(150, 56, 3, 9, &N);
  const std::vector<int> empty = {5, 17, 18, 40};
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(150, 60);
  Eigen::MatrixXd N_full = Eigen::MatrixXd::Zero(60, 3 + 4);
  for (int c = 0, a = 0; c < 60; ++c) {
    if (std::find(empty.begin(), empty.end(), c) != empty.end()) continue;
    B.col(c) = A.col(a);
    N_full.row(c).head(3) = N.row(a);
    ++a;
  }
  for (std::size_t i = 0; i < empty.size(); ++i) N_full(empty[i], 3 + static_cast<Eigen::Index>(i)) = 1.0;
  for (NullSpaceMethod method : {NullSpaceMethod::kDense, NullSpaceMethod::kSparse}) {
    const JacobianNullSpace n = ComputeJacobianNullSpace(ToCrs(B), Forced(method)).value();
    ASSERT_EQ(n.nullity(), 7) << ToString(method);
    EXPECT_EQ(n.deflated, 4) << ToString(method);
    EXPECT_LT(MaxPrincipalAngle(n.basis, N_full), 1e-9) << ToString(method);
    EXPECT_EQ(n.smallest_singular_values.head(4).norm(), 0.0) << ToString(method);
  }
}

TEST(JacobianNullSpace, SparseMatchesDenseOnASmootherJacobian) {
  // The stacked Jacobian of the measurements of a short flight (paper case 2,
  // 3 s segments): null space translation x, y, z and yaw.
  testing::BuiltProblem b = testing::Build(testing::Shortened("paper-case-2", 3.0), GaugeMode::kFree);
  const ProblemJacobian J = ExtractJacobian(b.problem.get(), IsData, true);
  const JacobianNullSpace dense = ComputeJacobianNullSpace(J.J, Forced(NullSpaceMethod::kDense)).value();
  const JacobianNullSpace sparse = ComputeJacobianNullSpace(J.J, Forced(NullSpaceMethod::kSparse)).value();
  EXPECT_EQ(dense.nullity(), 4);
  EXPECT_EQ(sparse.nullity(), 4);
  EXPECT_LT(MaxPrincipalAngle(dense.basis, sparse.basis), 1e-8);
  const Eigen::MatrixXd A = ToDense(J.J);
  EXPECT_LT((A * sparse.basis).norm(), 1e-9 * A.norm());
  EXPECT_GT(sparse.gap, 1e3);
}

TEST(JacobianNullSpace, WideJacobianFewerRowsThanTheBlock) {
  // 18 rows, 60 columns: a null space of 42 directions, found by a block
  // wider than the matrix is tall.
  Eigen::MatrixXd N;
  const Eigen::MatrixXd A = Planted(18, 60, 42, 11, &N);
  for (NullSpaceMethod method : {NullSpaceMethod::kDense, NullSpaceMethod::kSparse}) {
    const JacobianNullSpace n = ComputeJacobianNullSpace(ToCrs(A), Forced(method)).value();
    ASSERT_EQ(n.nullity(), 42) << ToString(method);
    EXPECT_LT(MaxPrincipalAngle(n.basis, N), 1e-9) << ToString(method);
    EXPECT_LT((A * n.basis).norm(), 1e-9 * A.norm()) << ToString(method);
  }
}

TEST(JacobianNullSpace, DirectionUnderTheToleranceWithoutAGapIsWeak) {
  // Scaled singular values 1, ..., then 5e-10 (under the 1e-9 tolerance) with
  // 2e-9 above it: no gap of 1e3 separates it, so it is weak, not null; an
  // exact null direction below it is null across the gap from 5e-10 to
  // rounding.
  const int n = 40;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd Q1 = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return g(rng); });
  Eigen::MatrixXd Q2 = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return g(rng); });
  const Eigen::MatrixXd U = Eigen::HouseholderQR<Eigen::MatrixXd>(Q1).householderQ();
  const Eigen::MatrixXd V = Eigen::HouseholderQR<Eigen::MatrixXd>(Q2).householderQ();
  Eigen::VectorXd sv = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  sv[n - 1] = 0.0;
  sv[n - 2] = 5e-10;
  sv[n - 3] = 2e-9;
  const Eigen::MatrixXd A = U * sv.asDiagonal() * V.transpose();
  const JacobianNullSpace r = ComputeJacobianNullSpace(ToCrs(A), Forced(NullSpaceMethod::kDense)).value();
  ASSERT_EQ(r.nullity(), 1);
  EXPECT_LT(AngleToSubspace(V.col(n - 1), r.basis), 1e-6);
  ASSERT_EQ(r.weak.cols(), 1);
  // The weak direction (of the column-scaled matrix, so only near V's
  // column): small under A, and not the null one.
  EXPECT_LT((A * r.weak).norm(), 1e-8 * A.norm());
  EXPECT_GT(AngleToSubspace(r.weak.col(0), r.basis), 1.0);
  EXPECT_LT(AngleToSubspace(V.col(n - 2), r.weak), 1e-2);
  EXPECT_GT(r.weak_singular_values[0], 0.0);
  // 5e-10 over the exact null direction's rounding-level singular value.
  EXPECT_GT(r.gap, 1e5);
}

}  // namespace
}  // namespace obslam
