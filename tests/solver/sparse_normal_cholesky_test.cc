// SparseNormalCholesky: the factor of the column-scaled normal matrix
// (J D)^T (J D) + beta I against the dense normal equations, and the shift
// that makes an information matrix singular in double precision factorable.

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "crs_matrix_utils.h"
#include "obslam/solver/sparse_normal_cholesky.h"

namespace obslam {
namespace {

using testing::ToCrs;

TEST(SparseNormalCholesky, SolvesTheColumnScaledNormalEquations) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(40, 9);
  for (Eigen::Index i = 0; i < J.rows(); ++i) {
    for (Eigen::Index j = 0; j < J.cols(); ++j) {
      if (u(rng) > 0.3) J(i, j) = 100.0 * u(rng) * static_cast<double>(j + 1);  // sparse, columns of mixed scale
    }
  }
  Eigen::VectorXd scale(9);
  for (Eigen::Index j = 0; j < 9; ++j) scale[j] = 1.0 / J.col(j).norm();
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(9, 2);
  const Eigen::MatrixXd Js = J * scale.asDiagonal();
  for (double beta : {0.0, 0.5}) {
    auto f = SparseNormalCholesky::Factor(ToCrs(J), scale, beta);
    ASSERT_TRUE(f.ok()) << f.status().message();
    const Eigen::MatrixXd A = Js.transpose() * Js + beta * Eigen::MatrixXd::Identity(9, 9);
    const Eigen::MatrixXd expected = A.llt().solve(B);
    EXPECT_LT((f.value()->Solve(B) - expected).norm(), 1e-10 * expected.norm()) << "beta " << beta;
  }
}

// Columns (1, 0) and (1, 1e-9): A = [[1, 1], [1, 1 + 1e-18]], exactly singular
// once rounded to double, as the long flights' heading-drift directions are.
TEST(SparseNormalCholesky, AnInformationSingularInDoubleFactorsOnlyWithAShift) {
  Eigen::MatrixXd J(2, 2);
  J << 1.0, 1.0, 0.0, 1e-9;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(2);
  const auto singular = SparseNormalCholesky::Factor(ToCrs(J), ones, 0.0);
  ASSERT_FALSE(singular.ok());
  EXPECT_NE(singular.status().message().find("singular at parameter"), std::string::npos)
      << singular.status().message();

  const double beta = 1e-12;
  const auto shifted = SparseNormalCholesky::Factor(ToCrs(J), ones, beta);
  ASSERT_TRUE(shifted.ok()) << shifted.status().message();
  // Reference in long double: (A + beta I)^{-1} b, condition 2e12, so a
  // double solve is good to about 1e-4 relative.
  using MatrixL = Eigen::Matrix<long double, 2, 2>;
  MatrixL A;
  const long double e = 1e-9L;
  A << 1.0L + beta, 1.0L, 1.0L, 1.0L + e * e + beta;
  const Eigen::Matrix<long double, 2, 1> x = A.inverse() * Eigen::Matrix<long double, 2, 1>(1.0L, 0.0L);
  const Eigen::Vector2d expected = x.cast<double>();
  const Eigen::MatrixXd got = shifted.value()->Solve(Eigen::Vector2d(1.0, 0.0));
  EXPECT_LT((got.col(0) - expected).norm(), 1e-3 * expected.norm()) << got.transpose() << " vs " << expected.transpose();
}

}  // namespace
}  // namespace obslam
