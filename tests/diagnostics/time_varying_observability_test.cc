#include "obslam/diagnostics/time_varying_observability.h"

#include <gtest/gtest.h>

#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/subspace.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

using testing::PaperCase;
using testing::TomInputs;

// span{translations, N_yaw}: the expected null space.
Eigen::MatrixXd GaugeSpace(const Scenario& s) {
  const int n = 9 + 3 * static_cast<int>(s.landmarks.size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, 4);
  G.topLeftCorner<3, 3>().setIdentity();
  for (int l = 0; l < static_cast<int>(s.landmarks.size()); ++l) G.block(9 + 3 * l, 0, 3, 3).setIdentity();
  G.col(3) = testing::YawNullVector(s);
  return OrthonormalBasis(G);
}

TEST(TimeVaryingObservability, NullityFourForEveryPaperCase) {
  for (int c = 1; c <= 4; ++c) {
    const TomInputs in(PaperCase(c));
    const RankResult r = ComputeNumericalRank(in.DenseTimeVarying());
    EXPECT_EQ(r.rank, 11) << "case " << c;
    EXPECT_EQ(r.nullity(), 4) << "case " << c;
    EXPECT_GT(r.gap, 1e6);
    EXPECT_LT(MaxPrincipalAngle(r.NullBasis(), GaugeSpace(in.scenario)), 1e-9) << "case " << c;
  }
}

TEST(TimeVaryingObservability, YawNullVectorIsAnnihilatedToRoundOff) {
  for (int c = 1; c <= 4; ++c) {
    const TomInputs in(PaperCase(c));
    const Eigen::MatrixXd Q = in.DenseTimeVarying();
    const Eigen::VectorXd n = testing::YawNullVector(in.scenario);
    EXPECT_LT(testing::ScaledResidual(Q, n), 1e-14) << "case " << c;
  }
}

TEST(TimeVaryingObservability, PaperSignGivesSpuriousYawInformation) {
  // With +[r x] the measurement model is inconsistent with F: yaw is no
  // longer annihilated and the TOM gains a rank.
  const TomInputs in(PaperCase(2));
  const Eigen::MatrixXd Q = in.DenseTimeVarying(AttitudeSign::kPaper);
  const Eigen::VectorXd n = testing::YawNullVector(in.scenario);
  EXPECT_GT(testing::ScaledResidual(Q, n), 1e-6);
  EXPECT_EQ(ComputeNumericalRank(Q).rank, 12);
}

TEST(TimeVaryingObservability, RowsAreTheLinearisedMeasurementOfThePerturbedFlight) {
  // Perturbing the initial state by dx0 (and the landmarks by dm) changes the
  // nav-frame relative position at t_k by [H Phi | I] (dx0, dm) to first order.
  const TomInputs in(PaperCase(4));
  const Eigen::MatrixXd Q = in.DenseTimeVarying();
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(15);
  dx << 1e-3, -2e-3, 5e-4, 1e-4, -3e-4, 2e-4, 0, 0, 0, 1e-3, 0, -1e-3, 2e-3, 1e-3, 0;
  Scenario perturbed = in.scenario;
  perturbed.initial.p_n += dx.head<3>();
  perturbed.initial.v_n += dx.segment<3>(3);
  perturbed.landmarks[0].m_n += dx.segment<3>(9);
  perturbed.landmarks[1].m_n += dx.segment<3>(12);
  const SegmentsTrajectory traj(perturbed.initial, perturbed.trajectory.segments, perturbed.gravity_n());
  // The first observation rows at the last epoch: landmarks 0 and 1.
  const CameraEpoch& last = in.schedule.epochs.back();
  const int row = static_cast<int>(Q.rows()) - 6;
  for (int i = 0; i < 2; ++i) {
    const int l = last.landmarks[static_cast<std::size_t>(i)];
    const Eigen::Vector3d r_true =
        in.landmarks_n[static_cast<std::size_t>(l)] - in.trajectory.Sample(last.t_ns).state.p_n;
    const Eigen::Vector3d r_pert =
        perturbed.landmarks[static_cast<std::size_t>(l)].m_n - traj.Sample(last.t_ns).state.p_n;
    const Eigen::Vector3d predicted = Q.middleRows(row + 3 * i, 3) * dx;
    EXPECT_LT((r_pert - r_true - predicted).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace obslam
