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
  const Eigen::MatrixXd N = fast.NullBasis();
  ASSERT_EQ(N.cols(), dense.null_space.cols()) << what;
  EXPECT_LT(MaxPrincipalAngle(N, dense.null_space), 1e-8) << what;
  // The null axes are the zero columns, apart from the rest of the basis.
  for (int j : fast.null_axes) {
    EXPECT_EQ(Q.col(j).norm(), 0.0) << what << ": column " << j;
    EXPECT_EQ(fast.null_space.row(j).norm(), 0.0) << what << ": column " << j;
  }
  // Every fast null vector is annihilated by the stacked matrix.
  const Eigen::VectorXd d = UnitColumnScales(Q);
  for (Eigen::Index i = 0; i < N.cols(); ++i) {
    const Eigen::VectorXd n = N.col(i);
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

TEST(LandmarkEliminatedTom, LandmarksMixingRelativePositionAndBearingRowsMatchTheDensePath) {
  // Relative-position blocks keep a landmark's factor in closed form; a
  // bearing block turns it into the general factor. Any order of the two, a
  // landmark seen once, one seen by bearings only, one by bearings along one
  // ray (d: its depth is free), one never seen, and one null direction
  // through the vehicle and the landmarks: every block of landmark l maps
  // x_null to the same c_l, so (x_null, dm_l = -c_l) is null.
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const auto random = [&](auto m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = g(rng);
    return m;
  };
  for (int trial = 0; trial < 10; ++trial) {
    const int landmarks = 6;
    DenseTom dense(landmarks);
    LandmarkEliminatedTom fast(landmarks);
    const Eigen::Matrix<double, 9, 1> x_null = random(Eigen::Matrix<double, 9, 1>());
    const auto rows_mapping_null_to = [&](const Eigen::Vector3d& c) {
      const Eigen::Matrix<double, 3, 9> A = random(Eigen::Matrix<double, 3, 9>());
      return Eigen::Matrix<double, 3, 9>(A - (A * x_null - c) * x_null.transpose() / x_null.squaredNorm());
    };
    Eigen::VectorXd n = Eigen::VectorXd::Zero(9 + 3 * landmarks);
    n.head<9>() = x_null;
    const std::vector<std::string> kinds = {"rrbrr", "brrbr", "r", "bbb", "", "ddd"};
    const Eigen::Vector3d ray = random(Eigen::Vector3d()).normalized();
    Eigen::VectorXd depth = Eigen::VectorXd::Zero(9 + 3 * landmarks);
    depth.segment<3>(9 + 3 * 5) = ray;
    for (int l = 0; l < landmarks; ++l) {
      const Eigen::Vector3d c = random(Eigen::Vector3d());
      if (!kinds[static_cast<std::size_t>(l)].empty()) n.segment<3>(9 + 3 * l) = -c;
      for (char kind : kinds[static_cast<std::size_t>(l)]) {
        const Eigen::Matrix<double, 3, 9> A = rows_mapping_null_to(c);
        if (kind == 'r') {
          dense.AddLandmarkRows(l, A);
          fast.AddLandmarkRows(l, A);
        } else {
          Eigen::Matrix<double, 2, 3> M = random(Eigen::Matrix<double, 2, 3>());
          if (kind == 'd') M -= (M * ray) * ray.transpose();
          dense.AddBearingRows(l, M, A);
          fast.AddBearingRows(l, M, A);
        }
      }
    }
    const Eigen::Matrix<double, 3, 9> V = rows_mapping_null_to(Eigen::Vector3d::Zero());
    dense.AddVehicleRows(V);
    fast.AddVehicleRows(V);
    ASSERT_EQ(fast.rows(), dense.rows());
    const std::string what = "trial " + std::to_string(trial);
    const RankResult r = fast.Analyze({});
    ExpectSameAsDense(dense.Matrix(), r, what);
    // The null space: n, the free depth and the never-seen landmark's three
    // axes, in an orthonormal basis.
    ASSERT_EQ(r.nullity(), 1 + 1 + 3) << what;
    EXPECT_EQ(r.null_axes, (std::vector<int>{9 + 12, 9 + 13, 9 + 14})) << what;
    EXPECT_LT(MaxPrincipalAngle(n.normalized(), r.null_space), 1e-8) << what;
    EXPECT_LT(MaxPrincipalAngle(depth, r.null_space), 1e-8) << what;
    const Eigen::MatrixXd N = r.NullBasis();
    EXPECT_LT((N.transpose() * N - Eigen::MatrixXd::Identity(5, 5)).norm(), 1e-12) << what;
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
