#include "obslam/diagnostics/gauge_directions.h"

#include <gtest/gtest.h>

#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/subspace.h"
#include "scenario_fixtures.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::TomInputs;

StateLayout TwoLandmarks() {
  StateLayout layout;
  layout.landmark_ids = {1, 2};
  return layout;
}

const GaugeDirection& Find(const std::vector<GaugeDirection>& d, const std::string& name) {
  for (const GaugeDirection& g : d) {
    if (g.name == name) return g;
  }
  ADD_FAILURE() << "no gauge " << name;
  return d.front();
}

TEST(GaugeDirections, YawIsTheDesignNullVector) {
  const TomInputs in(testing::PaperCase(2));
  NavState x0 = in.scenario.initial;
  const auto dict = GaugeDictionary(TwoLandmarks(), {x0}, in.landmarks_n);
  const Eigen::VectorXd expected = testing::YawNullVector(in.scenario).normalized();
  EXPECT_TRUE(testing::MatricesNear(Find(dict, "yaw").basis, expected, 1e-15));
  // Translation x moves the vehicle and both landmarks, nothing else.
  Eigen::VectorXd tx = Eigen::VectorXd::Zero(15);
  tx[0] = tx[9] = tx[12] = 1.0;
  EXPECT_TRUE(testing::MatricesNear(Find(dict, "translation_x").basis, tx.normalized(), 1e-15));
  // Roll: rotation about nav x through the origin; psi = -e_x.
  const Eigen::VectorXd roll = Find(dict, "roll").basis;
  EXPECT_LT(roll[6], 0.0);
  EXPECT_EQ(roll[7], 0.0);
  EXPECT_EQ(Find(dict, "landmark_2").dimension(), 3);
  Eigen::MatrixXd expected_lm = Eigen::MatrixXd::Zero(15, 3);
  expected_lm.bottomRows<3>().setIdentity();
  EXPECT_TRUE(testing::MatricesNear(Find(dict, "landmark_2").Basis(15), expected_lm, 0.0));
  EXPECT_EQ(Find(dict, "landmark_2").landmark, 1);
}

TEST(GaugeDirections, RotationMovesEveryStateOfAMultiStateLayout) {
  StateLayout layout;
  layout.vehicle_states = 2;
  layout.landmark_ids = {7};
  NavState a, b;
  a.p_n = {1, 2, 3};
  a.v_n = {0.1, 0, 0};
  b.p_n = {4, 5, 6};
  b.v_n = {0, 1, 0};
  const auto dict = GaugeDictionary(layout, {a, b}, {Eigen::Vector3d(10, 0, 0)});
  Eigen::VectorXd yaw = Find(dict, "yaw").basis;
  yaw /= -yaw[8];  // psi_z of state 0 = -1
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(testing::MatricesNear(yaw.segment<3>(9), u.cross(b.p_n), 1e-14));
  EXPECT_TRUE(testing::MatricesNear(yaw.segment<3>(12), u.cross(b.v_n), 1e-14));
  EXPECT_TRUE(testing::MatricesNear(yaw.segment<3>(18), u.cross(Eigen::Vector3d(10, 0, 0)), 1e-14));
  EXPECT_EQ(layout.ColumnName(12), "x1.dv_x");
  EXPECT_EQ(layout.ColumnName(19), "dm7_y");
}

TEST(GaugeDirections, TimeVaryingNullSpaceIsFullyNamed) {
  const TomInputs in(testing::PaperCase(2));
  const RankResult r = ComputeNumericalRank(in.DenseTimeVarying());
  const auto dict = GaugeDictionary(TwoLandmarks(), {in.scenario.initial}, in.landmarks_n);
  const NullSpaceDescription d = DescribeNullSpace(TwoLandmarks(), dict, r.null_space, kGaugeAngleTolerance);
  EXPECT_EQ(d.gauges,
            std::vector<std::string>({"translation_x", "translation_y", "translation_z", "yaw"}));
  EXPECT_TRUE(d.unexplained.empty());
  EXPECT_FALSE(Membership(Find(dict, "roll"), r.null_space, kGaugeAngleTolerance).unobservable(Find(dict, "roll")));
  EXPECT_GT(Membership(Find(dict, "roll"), r.null_space, kGaugeAngleTolerance).max_angle_rad, 0.1);
}

TEST(GaugeDirections, LeftoverNullDirectionsAreReportedAsUnexplained) {
  // Segment 1 of case 2 (one landmark, LOM): the translations plus a local
  // rotation about the vertical that leaves the velocity alone.
  const TomInputs in(testing::PaperCase(2));
  const Eigen::MatrixXd Q = PwcsLocalObservabilityMatrix(in.pwcs, 0, {});
  const RankResult r = ComputeNumericalRank(Q);
  StateLayout layout;
  layout.landmark_ids = {1};
  const auto dict = GaugeDictionary(layout, {in.scenario.initial}, {in.landmarks_n[0]});
  const NullSpaceDescription d = DescribeNullSpace(layout, dict, r.null_space, kGaugeAngleTolerance);
  EXPECT_EQ(d.gauges, std::vector<std::string>({"translation_x", "translation_y", "translation_z"}));
  ASSERT_EQ(d.unexplained.size(), 1u);
  EXPECT_NE(d.unexplained[0].find("psi_z"), std::string::npos) << d.unexplained[0];
}

TEST(GaugeDirections, UnseenLandmarkIsItsOwnGauge) {
  Scenario s = testing::PaperCase(1);
  s.landmarks.push_back({9, {50, 50, 0}, false});
  const TomInputs in(s);
  StateLayout layout;
  layout.landmark_ids = {1, 2, 9};
  const RankResult r = ComputeNumericalRank(in.DenseTimeVarying());
  EXPECT_EQ(r.nullity(), 7);
  const auto dict = GaugeDictionary(layout, {s.initial}, in.landmarks_n);
  const NullSpaceDescription d = DescribeNullSpace(layout, dict, r.null_space, kGaugeAngleTolerance);
  EXPECT_EQ(d.gauges, std::vector<std::string>({"translation_x", "translation_y", "translation_z",
                                                "yaw", "landmark_9"}));
  EXPECT_TRUE(d.unexplained.empty());
}

}  // namespace
}  // namespace obslam
