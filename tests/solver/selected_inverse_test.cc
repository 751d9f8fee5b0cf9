// SelectedInverse (solver/src/selected_inverse.h): blocks of A^{-1},
// A = J^T J, and tr(A^{-1} B), against the dense inverse, on a well-conditioned sparse J shaped
// like the smoother's (a chain of 6-column states, 3-column points each seen
// from a few states, one point seen from all).

#include "selected_inverse.h"

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "crs_matrix_utils.h"
#include "normal_matrix.h"

namespace obslam::internal {
namespace {

constexpr int kStates = 30, kStateSize = 6, kPoints = 12;

Eigen::MatrixXd ChainJacobian(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = kStates * kStateSize + 3 * kPoints;
  std::vector<Eigen::RowVectorXd> rows;
  const auto add = [&](const std::vector<int>& cols) {
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
    for (int c : cols) row[c] = u(*rng) * (1.0 + 0.5 * (c % 3));
    rows.push_back(row);
  };
  const auto block = [](int first, int size) {
    std::vector<int> cols(static_cast<std::size_t>(size));
    for (int i = 0; i < size; ++i) cols[static_cast<std::size_t>(i)] = first + i;
    return cols;
  };
  for (int k = 0; k < kStates; ++k) {
    for (int i = 0; i < kStateSize; ++i) {  // a prior-like row per column, and a factor to the next state
      add({k * kStateSize + i});
      if (k + 1 < kStates) {
        std::vector<int> cols = block(k * kStateSize, 2 * kStateSize);
        add(cols);
      }
    }
  }
  for (int l = 0; l < kPoints; ++l) {
    const int point = kStates * kStateSize + 3 * l;
    const int first = l == 0 ? 0 : (5 * l) % kStates, last = l == 0 ? kStates - 1 : std::min(kStates - 1, first + 3);
    for (int k = first; k <= last; ++k) {
      for (int i = 0; i < 3; ++i) {
        std::vector<int> cols = block(k * kStateSize, kStateSize);
        const std::vector<int> p = block(point, 3);
        cols.insert(cols.end(), p.begin(), p.end());
        add(cols);
      }
    }
  }
  Eigen::MatrixXd J(static_cast<Eigen::Index>(rows.size()), n);
  for (std::size_t r = 0; r < rows.size(); ++r) J.row(static_cast<Eigen::Index>(r)) = rows[r];
  return J;
}

TEST(SelectedInverse, BlocksOfCoupledColumnsAreThoseOfTheDenseInverse) {
  std::mt19937 rng(5);
  const Eigen::MatrixXd J = ChainJacobian(&rng);
  const Eigen::MatrixXd A = J.transpose() * J;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const double condition = svd.singularValues()(0) / svd.singularValues().tail(1)(0);
  ASSERT_LT(condition, 1e6);
  const Eigen::MatrixXd A_inv = A.inverse();
  StatusOr<std::unique_ptr<SelectedInverse>> S = SelectedInverse::Compute(testing::ToCrs(J));
  ASSERT_TRUE(S.ok()) << S.status().message();
  // Every row's columns are coupled by it: in the pattern of the factor.
  // Scrambled, with a repeated index, as the callers may pass them.
  int tested = 0;
  for (Eigen::Index r = 0; r < J.rows(); r += 5) {
    std::vector<int> idx;
    for (Eigen::Index c = 0; c < J.cols(); ++c) {
      if (J(r, c) != 0.0) idx.push_back(static_cast<int>(c));
    }
    std::shuffle(idx.begin(), idx.end(), rng);
    idx.push_back(idx.front());
    const auto n = static_cast<Eigen::Index>(idx.size());
    Eigen::MatrixXd expected(n, n);
    for (Eigen::Index a = 0; a < n; ++a) {
      for (Eigen::Index b = 0; b < n; ++b) expected(a, b) = A_inv(idx[a], idx[b]);
    }
    const Eigen::MatrixXd symmetric = S.value()->Block(idx);
    ASSERT_LT((symmetric - expected).norm(), 1e-10 * condition * expected.norm()) << "row " << r;
    ++tested;
  }
  EXPECT_GT(tested, 50);
}

// tr(A^{-1} A_R), A_R the Gram matrix of some of J's rows (a noise group's
// leverages summed: noise_consistency.h), against the dense inverse.
TEST(SelectedInverse, TraceProductIsThatOfTheDenseInverse) {
  std::mt19937 rng(6);
  const Eigen::MatrixXd J = ChainJacobian(&rng);
  const Eigen::MatrixXd A_inv = (J.transpose() * J).inverse();
  const ceres::CRSMatrix crs = testing::ToCrs(J);
  StatusOr<std::unique_ptr<SelectedInverse>> S = SelectedInverse::Compute(crs);
  ASSERT_TRUE(S.ok()) << S.status().message();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(J.cols());
  const int third = static_cast<int>(J.rows() / 3);
  for (const RowRanges& rows : {RowRanges{{0, static_cast<int>(J.rows())}}, RowRanges{{0, third}},
                                RowRanges{{third, 2 * third}, {2 * third + 5, static_cast<int>(J.rows())}}}) {
    double expected = 0.0;
    for (const auto& [begin, end] : rows) {
      const Eigen::MatrixXd J_R = J.middleRows(begin, end - begin);
      expected += (J_R * A_inv * J_R.transpose()).trace();
    }
    EXPECT_NEAR(S.value()->TraceProduct(NormalMatrix(crs, ones, rows)), expected, 1e-9 * J.cols());
  }
  // All rows: tr(I), the number of columns.
  EXPECT_NEAR(S.value()->TraceProduct(NormalMatrix(crs, ones)), static_cast<double>(J.cols()), 1e-9 * J.cols());
}

}  // namespace
}  // namespace obslam::internal
