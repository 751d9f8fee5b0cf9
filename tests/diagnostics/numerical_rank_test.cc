#include "obslam/diagnostics/numerical_rank.h"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "obslam/diagnostics/subspace.h"
#include "test_utils.h"

namespace obslam {
namespace {

Eigen::MatrixXd RandomOrthonormal(std::mt19937& rng, int n, int k) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(n, k);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < k; ++j) A(i, j) = g(rng);
  }
  return OrthonormalBasis(A);
}

// A (m x n) of rank r whose columns are then scaled by factors over 6 decades
// (an error state in m, m/s and rad along a long flight spans about 5).
struct Known {
  Eigen::MatrixXd Q;
  Eigen::MatrixXd null_space;  // orthonormal, of the scaled matrix
};
Known KnownRank(std::mt19937& rng, int m, int n, int r) {
  const Eigen::MatrixXd U = RandomOrthonormal(rng, m, r);
  const Eigen::MatrixXd V = RandomOrthonormal(rng, n, n);
  Eigen::VectorXd s(r);
  for (int i = 0; i < r; ++i) s[i] = std::pow(10.0, -2.0 * i / std::max(1, r - 1));  // 1 ... 1e-2
  const Eigen::MatrixXd A = U * s.asDiagonal() * V.leftCols(r).transpose();
  std::uniform_real_distribution<double> e(-3.0, 3.0);
  Eigen::VectorXd scale(n);
  for (int j = 0; j < n; ++j) scale[j] = std::pow(10.0, e(rng));
  // Q = A diag(scale): null(Q) = diag(1/scale) null(A).
  Known k;
  k.Q = A * scale.asDiagonal();
  k.null_space = OrthonormalBasis(scale.cwiseInverse().asDiagonal() * V.rightCols(n - r));
  return k;
}

TEST(NumericalRank, FindsRankAndNullSpaceOfBadlyScaledMatrices) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 4 + trial % 9;
    const int r = 1 + trial % n;
    const Known k = KnownRank(rng, 3 * n, n, r == n ? n - 1 : r);
    const RankResult result = ComputeNumericalRank(k.Q);
    ASSERT_EQ(result.rank, n - k.null_space.cols()) << "trial " << trial;
    // Column scales span 6 decades; the unscaled basis is accurate to about
    // eps times that ratio (numerical_rank.h).
    EXPECT_LT(MaxPrincipalAngle(result.null_space, k.null_space), 1e-9) << "trial " << trial;
    // Orthonormal and annihilated (relative to the scaled matrix).
    EXPECT_TRUE(testing::MatricesNear(result.null_space.transpose() * result.null_space,
                                      Eigen::MatrixXd::Identity(result.nullity(), result.nullity()),
                                      1e-12));
    EXPECT_GT(result.gap, 1e6);
  }
}

TEST(NumericalRank, GapIsTheRatioAtTheDecision) {
  // Columns 0 and 1 are parallel up to 1e-12: after scaling the singular
  // values are about (sqrt 2, 1, 1e-12 / sqrt 2).
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(3, 3);
  Q << 1, 1, 0,  //
      0, 1e-12, 0,  //
      0, 0, 5;
  const RankResult r = ComputeNumericalRank(Q);
  ASSERT_EQ(r.rank, 2);
  EXPECT_NEAR(r.singular_values[2], 1e-12 / std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(r.gap, r.singular_values[1] / r.singular_values[2]);
  EXPECT_DOUBLE_EQ(r.tolerance, 1e-9 * r.singular_values[0]);
  // The null direction: column 0 minus column 1 (in unscaled coordinates).
  Eigen::VectorXd n(3);
  n << 1, -1, 0;
  EXPECT_LT(AngleToSubspace(n, r.null_space), 1e-9);

  const RankResult full = ComputeNumericalRank(Eigen::MatrixXd::Identity(3, 3));
  EXPECT_TRUE(std::isinf(full.gap));
  const RankResult z = ComputeNumericalRank(Eigen::MatrixXd::Zero(5, 3));
  EXPECT_EQ(z.rank, 0);
  EXPECT_EQ(z.nullity(), 3);
  EXPECT_EQ(z.gap, 0.0);
}

TEST(NumericalRank, NullDirectionsResolvedAboveTheExactOnes) {
  // The data Jacobian of a constant-attitude flight at its solution (relative
  // to sigma_1): four exact gauges, the two tilt/accelerometer-bias pairs
  // under the 1e-9 tolerance, then the observable directions.
  const Eigen::VectorXd s =
      (Eigen::VectorXd(8) << 1.5e-16, 1.9e-16, 4.6e-16, 1.7e-15, 3.4e-10, 9.9e-10, 3.6e-6, 6.6e-6).finished();
  ToleranceSplit split = SplitNullAbove(s, 6, 2, 1e3);
  ASSERT_TRUE(split.found);
  EXPECT_NEAR(split.gap, 3.4e-10 / 1.7e-15, 1.0);
  ASSERT_EQ(split.values.size(), 2);
  EXPECT_EQ(split.values[0], 3.4e-10);
  EXPECT_EQ(split.values[1], 9.9e-10);
  // Not apart from the exact ones: one of the pairs taken for an exact one,
  // or a gap under min_gap.
  EXPECT_FALSE(SplitNullAbove(s, 6, 1, 1e3).found);
  EXPECT_FALSE(SplitNullAbove(s, 6, 2, 1e6).found);
  // Exact zeros (never-observed landmarks) below resolved values, and below
  // rounding, which is not resolved.
  split = SplitNullAbove((Eigen::VectorXd(3) << 0.0, 0.0, 1e-12).finished(), 3, 1, 1e3);
  EXPECT_TRUE(split.found);
  EXPECT_NEAR(split.gap, 1e-12 / std::numeric_limits<double>::epsilon(), 1e-3);
  EXPECT_FALSE(SplitNullAbove((Eigen::VectorXd(3) << 0.0, 0.0, 1e-15).finished(), 3, 1, 1e3).found);
  // Nothing left below, nothing extra, or more null values than computed.
  EXPECT_FALSE(SplitNullAbove(s, 2, 2, 1e3).found);
  EXPECT_FALSE(SplitNullAbove(s, 6, 0, 1e3).found);
  EXPECT_FALSE(SplitNullAbove(s, 9, 2, 1e3).found);
}

TEST(NumericalRank, NullOnlyAcrossAGap) {
  const auto split = [](std::vector<double> v) {
    return SplitAtGap(Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())), 1e-9, 1e3);
  };
  // A clear gap: 4 null.
  NullSplit s = split({0, 1e-17, 2e-17, 3e-17, 1e-7, 1e-3});
  EXPECT_EQ(s.null, 4);
  EXPECT_EQ(s.weak, 0);
  EXPECT_NEAR(s.gap, 1e-7 / 3e-17, 1e-3 * 1e-7 / 3e-17);
  // The posed case: 1.0e-9 under the 1.6e-9 tolerance, 5e-8 next: weak.
  s = SplitAtGap((Eigen::VectorXd(3) << 1.0e-9, 5e-8, 1.0).finished(), 1.6e-9, 1e3);
  EXPECT_EQ(s.null, 0);
  EXPECT_EQ(s.weak, 1);
  // Exact nulls, then an unseparated one under the tolerance.
  s = split({0, 0, 5e-10, 2e-9});
  EXPECT_EQ(s.null, 2);
  EXPECT_EQ(s.weak, 1);
  // Everything under the tolerance of a partial spectrum: the largest split with a gap.
  s = split({1e-20, 1e-19, 5e-10});
  EXPECT_EQ(s.null, 3);
  // Nothing under the tolerance.
  s = split({1e-3, 1});
  EXPECT_EQ(s.null + s.weak, 0);
  EXPECT_TRUE(std::isinf(s.gap));
}

TEST(NumericalRank, DecisionIsInvariantToColumnUnits) {
  std::mt19937 rng(12);
  const Known k = KnownRank(rng, 30, 10, 6);
  const RankResult a = ComputeNumericalRank(k.Q);
  Eigen::VectorXd units = Eigen::VectorXd::Ones(10);
  units.head(3).setConstant(1e-3);  // first three columns from m to km
  const RankResult b = ComputeNumericalRank(k.Q * units.asDiagonal());
  EXPECT_EQ(a.rank, b.rank);
  EXPECT_LT((a.singular_values - b.singular_values).norm(), 1e-12);
  // The null spaces are the same up to the change of units.
  EXPECT_LT(MaxPrincipalAngle(OrthonormalBasis(units.asDiagonal() * b.null_space), a.null_space), 1e-9);
}

TEST(NumericalRank, WideMatricesPadSingularValues) {
  Eigen::MatrixXd Q(2, 5);
  Q << 1, 2, 0, 0, 1,  //
      0, 1, 1, 0, 0;
  const RankResult r = ComputeNumericalRank(Q);
  EXPECT_EQ(r.rank, 2);
  EXPECT_EQ(r.singular_values.size(), 5);
  EXPECT_EQ(r.nullity(), 3);
  EXPECT_LT((Q * r.null_space).norm(), 1e-14);
}

}  // namespace
}  // namespace obslam
