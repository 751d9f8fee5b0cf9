#include "obslam/diagnostics/pwcs_observability.h"

#include <random>

#include <gtest/gtest.h>

#include "obslam/diagnostics/dense_tom.h"

#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/observable_modes.h"
#include "obslam/diagnostics/subspace.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

using testing::PaperCase;
using testing::TomInputs;

// The three translations over (x0, dm1, dm2).
Eigen::MatrixXd Translations(int landmarks) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(9 + 3 * landmarks, 3);
  T.topRows<3>().setIdentity();
  for (int l = 0; l < landmarks; ++l) T.block(9 + 3 * l, 0, 3, 3).setIdentity();
  return OrthonormalBasis(T);
}

TEST(PwcsObservability, PaperCaseTwoSegmentOneLomHasRankEightOfTwelve) {
  const TomInputs in(PaperCase(2));
  const Eigen::MatrixXd Q = PwcsLocalObservabilityMatrix(in.pwcs, 0, {});
  ASSERT_EQ(Q.cols(), 12);
  EXPECT_EQ(ComputeNumericalRank(Q).rank, 8);
  const Eigen::MatrixXd Q2 = PwcsLocalObservabilityMatrix(in.pwcs, 1, {});
  ASSERT_EQ(Q2.cols(), 15);
  EXPECT_EQ(ComputeNumericalRank(Q2).rank, 11);
}

TEST(PwcsObservability, TomRankTwelveOfFifteenForEveryCaseSignAndTransition) {
  for (int c = 1; c <= 4; ++c) {
    const TomInputs in(PaperCase(c));
    for (AttitudeSign sign : {AttitudeSign::kConsistent, AttitudeSign::kPaper}) {
      for (TransitionOrder order : {TransitionOrder::kExact, TransitionOrder::kFirstOrder}) {
        PwcsOptions options;
        options.sign = sign;
        options.transition = order;
        const RankResult r = ComputeNumericalRank(in.DensePwcs(options));
        EXPECT_EQ(r.columns, 15);
        EXPECT_EQ(r.rank, 12) << "case " << c << " sign " << ToString(sign) << " " << ToString(order);
        // The null space is exactly the three translations.
        EXPECT_LT(MaxPrincipalAngle(r.NullBasis(), Translations(2)), 1e-9) << "case " << c;
      }
    }
  }
}

TEST(PwcsObservability, ObservableModesAreThePapers) {
  StateLayout layout;
  layout.landmark_ids = {1, 2};
  for (int c = 1; c <= 4; ++c) {
    const TomInputs in(PaperCase(c));
    const RankResult r = ComputeNumericalRank(in.DensePwcs());
    const ObservableModes modes = NameObservableModes(layout, r.null_space, r.null_axes, r.rank);
    EXPECT_EQ(modes.named, std::vector<std::string>({"dv", "psi", "dp - dm2", "dm1 - dm2"}))
        << "case " << c;
    EXPECT_EQ(modes.unnamed_dimension, 0);
  }
}

TEST(PwcsObservability, TruncationAtFSquaredGivesTheRankOfAllPowers) {
  for (int c = 1; c <= 4; ++c) {
    const TomInputs in(PaperCase(c));
    PwcsOptions all_powers;
    all_powers.max_power = 15 - 1;  // eq. 4: H F^k for k up to n - 1
    EXPECT_EQ(ComputeNumericalRank(in.DensePwcs(all_powers)).rank,
              ComputeNumericalRank(in.DensePwcs()).rank);
    for (int j = 0; j < 2; ++j) {
      const Eigen::MatrixXd Q2 = PwcsLocalObservabilityMatrix(in.pwcs, j, {});
      PwcsOptions lom_all;
      lom_all.max_power = static_cast<int>(Q2.cols()) - 1;
      const Eigen::MatrixXd Qn = PwcsLocalObservabilityMatrix(in.pwcs, j, lom_all);
      EXPECT_EQ(ComputeNumericalRank(Qn).rank, ComputeNumericalRank(Q2).rank);
      // The extra rows (k >= 3) are exactly zero.
      EXPECT_EQ(Qn.bottomRows(Qn.rows() - Q2.rows()).norm(), 0.0);
    }
  }
}

TEST(PwcsObservability, FrozenGeometryDoesNotAnnihilateTheYawDirection) {
  // ||Q N_yaw|| is far from round-off for the PWCS TOM: frozen r gives yaw
  // information the real system lacks (the time-varying TOM annihilates it).
  for (int c = 1; c <= 4; ++c) {
    const TomInputs in(PaperCase(c));
    const Eigen::MatrixXd Q = in.DensePwcs();
    const Eigen::VectorXd n = testing::YawNullVector(in.scenario);
    EXPECT_GT(testing::ScaledResidual(Q, n), 1e-6) << "case " << c;
  }
}

TEST(PwcsObservability, StreamedLomRowsAreTheLomsRows) {
  // The same rows in another order: equal Gram matrices Q^T Q, and as many rows.
  std::mt19937 rng(17);
  std::vector<TomInputs> flights;
  for (int c = 1; c <= 4; ++c) flights.emplace_back(PaperCase(c));
  for (int trial = 0; trial < 6; ++trial) flights.emplace_back(testing::RandomScenario(rng, trial % 2));
  for (const TomInputs& in : flights) {
    for (int j = 0; j < static_cast<int>(in.pwcs.segments.size()); ++j) {
      const Eigen::MatrixXd Q = PwcsLocalObservabilityMatrix(in.pwcs, j, {});
      DenseTom streamed(static_cast<int>(in.pwcs.segments[static_cast<std::size_t>(j)].seen.size()));
      AppendPwcsLomRows(in.pwcs, j, {}, &streamed);
      const Eigen::MatrixXd S = streamed.Matrix();
      ASSERT_EQ(S.rows(), Q.rows()) << in.scenario.name << " segment " << j;
      ASSERT_EQ(S.cols(), Q.cols());
      const Eigen::MatrixXd G = Q.transpose() * Q;
      EXPECT_LT((S.transpose() * S - G).norm(), 1e-12 * G.norm()) << in.scenario.name << " segment " << j;
    }
  }
}

TEST(PwcsObservability, SeenLandmarksFollowTheSchedule) {
  const TomInputs in(PaperCase(3));  // features 1,2 then 2
  ASSERT_EQ(in.pwcs.segments.size(), 2u);
  EXPECT_EQ(in.pwcs.segments[0].seen, std::vector<int>({0, 1}));
  EXPECT_EQ(in.pwcs.segments[1].seen, std::vector<int>({1}));
  EXPECT_EQ(in.pwcs.segments[1].p_start_n, Eigen::Vector3d(0, 5, 100));
}

}  // namespace
}  // namespace obslam
