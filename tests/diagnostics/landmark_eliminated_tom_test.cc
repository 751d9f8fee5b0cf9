#include "obslam/diagnostics/landmark_eliminated_tom.h"

#include <random>

#include <Eigen/SVD>

#include <gtest/gtest.h>

#include "obslam/diagnostics/subspace.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

using testing::TomInputs;

void ExpectSameAsDense(const Eigen::MatrixXd& Q, const RankResult& fast, const std::string& what) {
  const RankResult dense = ComputeNumericalRank(Q);
  ASSERT_EQ(fast.columns, dense.columns) << what;
  EXPECT_EQ(fast.rank, dense.rank) << what;
  ASSERT_EQ(fast.null_space.cols(), dense.null_space.cols()) << what;
  EXPECT_LT(MaxPrincipalAngle(fast.null_space, dense.null_space), 1e-8) << what;
  // Every fast null vector is annihilated by the stacked matrix.
  const Eigen::VectorXd d = UnitColumnScales(Q);
  for (Eigen::Index i = 0; i < fast.null_space.cols(); ++i) {
    const Eigen::VectorXd n = fast.null_space.col(i);
    EXPECT_LT((Q * n).norm(), 1e-9 * Q.norm() * (d.cwiseInverse().asDiagonal() * n).norm() + 1e-12)
        << what;
  }
}

TEST(LandmarkEliminatedTom, MatchesDensePathOnThePaperCases) {
  for (int c = 1; c <= 4; ++c) {
    const TomInputs in(testing::PaperCase(c));
    ExpectSameAsDense(in.DensePwcs(), in.EliminatedPwcs(), "pwcs case " + std::to_string(c));
    ExpectSameAsDense(in.DenseTimeVarying(), in.EliminatedTimeVarying(),
                      "time-varying case " + std::to_string(c));
  }
}

TEST(LandmarkEliminatedTom, MatchesDensePathOnRandomFlightsWithUnseenLandmarks) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const TomInputs in(testing::RandomScenario(rng, trial % 3));
    ExpectSameAsDense(in.DensePwcs(), in.EliminatedPwcs(), "pwcs trial " + std::to_string(trial));
    ExpectSameAsDense(in.DenseTimeVarying(), in.EliminatedTimeVarying(),
                      "time-varying trial " + std::to_string(trial));
  }
}

TEST(LandmarkEliminatedTom, SingularValuesAreThoseOfTheProjectedMatrix) {
  // Reduced singular values equal those of the explicit projection of the
  // x0 columns orthogonal to the landmark columns, with the full-matrix scales.
  const TomInputs in(testing::PaperCase(2));
  const Eigen::MatrixXd Q = in.DenseTimeVarying();
  const Eigen::MatrixXd B = Q.rightCols(Q.cols() - 9);
  const Eigen::MatrixXd Bq = OrthonormalBasis(B);
  const Eigen::MatrixXd A = Q.leftCols(9) - Bq * (Bq.transpose() * Q.leftCols(9));
  const Eigen::VectorXd d = UnitColumnScales(Q).head(9);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A * d.asDiagonal());
  const RankResult fast = in.EliminatedTimeVarying();
  ASSERT_EQ(fast.singular_values.size(), 9);
  EXPECT_LT((fast.singular_values - svd.singularValues()).norm(), 1e-10 * svd.singularValues()[0]);
}

}  // namespace
}  // namespace obslam
