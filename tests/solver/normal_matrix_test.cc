// The block-formed normal matrix (solver/src/normal_matrix.h) against the
// dense (J D)^T (J D), on Jacobians shaped like a least-squares problem's
// (residual blocks on parameter blocks, consecutive blocks on the same
// ones) and on ones that are not (runs cut anywhere, empty rows, a column
// no row holds).

#include "normal_matrix.h"

#include <random>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "crs_matrix_utils.h"

namespace obslam::internal {
namespace {

using testing::ToCrs;

// The symmetric matrix the upper triangle stands for, checking its layout:
// ascending rows at or above the diagonal in every column.
Eigen::MatrixXd Expand(const UpperTriangleCsc& A) {
  EXPECT_EQ(A.p.size(), static_cast<std::size_t>(A.n) + 1);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(A.n, A.n);
  for (int c = 0; c < A.n; ++c) {
    for (int k = A.p[c]; k < A.p[c + 1]; ++k) {
      EXPECT_LE(A.i[k], c) << "column " << c;
      if (k > A.p[c]) {
        EXPECT_LT(A.i[k - 1], A.i[k]) << "column " << c;
      }
      out(A.i[k], c) = out(c, A.i[k]) = A.x[k];
    }
  }
  return out;
}

// Residual blocks of 1-3 rows on 1-4 of `sizes`' parameter blocks, each
// repeated 1-4 times on the same blocks; a row's entries are all nonzero.
Eigen::MatrixXd ProblemShapedJacobian(const std::vector<int>& sizes, int residual_blocks, std::mt19937* rng) {
  std::vector<int> start = {0};
  for (int s : sizes) start.push_back(start.back() + s);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(sizes.size()) - 1);
  std::vector<Eigen::RowVectorXd> rows;
  for (int b = 0; b < residual_blocks; ++b) {
    std::vector<bool> on(sizes.size(), false);
    for (int n = 1 + (*rng)() % 4; n > 0; --n) on[static_cast<std::size_t>(pick(*rng))] = true;
    const int repeats = 1 + static_cast<int>((*rng)() % 4);
    const int m = 1 + static_cast<int>((*rng)() % 3);
    for (int r = 0; r < repeats * m; ++r) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(start.back());
      for (std::size_t p = 0; p < sizes.size(); ++p) {
        for (int c = start[p]; on[p] && c < start[p + 1]; ++c) row[c] = ((*rng)() % 2 ? 1.0 : -1.0) * u(*rng) * (c + 1);
      }
      rows.push_back(row);
    }
  }
  Eigen::MatrixXd J(static_cast<Eigen::Index>(rows.size()), start.back());
  for (std::size_t r = 0; r < rows.size(); ++r) J.row(static_cast<Eigen::Index>(r)) = rows[r];
  return J;
}

void ExpectDenseNormalMatrix(const Eigen::MatrixXd& J) {
  Eigen::VectorXd d(J.cols());
  for (Eigen::Index c = 0; c < J.cols(); ++c) d[c] = J.col(c).norm() > 0.0 ? 1.0 / J.col(c).norm() : 1.0;
  const Eigen::MatrixXd Js = J * d.asDiagonal();
  const Eigen::MatrixXd expected = Js.transpose() * Js;
  const UpperTriangleCsc A = NormalMatrix(ToCrs(J), d);
  ASSERT_EQ(A.n, J.cols());
  EXPECT_LT((Expand(A) - expected).cwiseAbs().maxCoeff(), 1e-14 * J.rows());
  // No entry beyond those some row couples.
  int coupled = 0;
  for (Eigen::Index c = 0; c < J.cols(); ++c) {
    for (Eigen::Index r = 0; r <= c; ++r) coupled += ((J.col(r).array() != 0.0) && (J.col(c).array() != 0.0)).any();
  }
  EXPECT_EQ(A.p.back(), coupled);
}

TEST(NormalMatrix, IsTheDenseNormalMatrixOfAProblemShapedJacobian) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<int> sizes;
    for (int b = 0; b < 8; ++b) sizes.push_back(1 + static_cast<int>(rng() % 9));
    ExpectDenseNormalMatrix(ProblemShapedJacobian(sizes, 12, &rng));
  }
}

TEST(NormalMatrix, IsTheDenseNormalMatrixOfAnySparseJacobian) {
  // Entries anywhere: runs of every length, rows sharing some columns and
  // not others, an empty row, a column no row holds (its diagonal absent).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(30, 17);
    for (Eigen::Index r = 0; r < J.rows(); ++r) {
      for (Eigen::Index c = 0; c < J.cols(); ++c) {
        if (u(rng) > 0.4) J(r, c) = u(rng);
      }
    }
    J.row(trial % 30).setZero();
    J.col(trial % 17).setZero();
    ExpectDenseNormalMatrix(J);
  }
}

}  // namespace
}  // namespace obslam::internal
