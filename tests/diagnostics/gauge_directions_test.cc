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

TEST(GaugeDirections, VehicleEntriesAreTheFirstStatesError) {
  const TomInputs in(testing::PaperCase(2));
  const NavState& x0 = in.scenario.initial;
  const auto dict = GaugeDictionary(TwoLandmarks(), x0);
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  Eigen::Matrix<double, 9, 1> yaw;
  yaw << u.cross(x0.p_n), u.cross(x0.v_n), -u;
  EXPECT_TRUE(testing::MatricesNear(Find(dict, "yaw").x0, yaw, 1e-15));
  Eigen::Matrix<double, 9, 1> tx = Eigen::Matrix<double, 9, 1>::Zero();
  tx[0] = 1.0;
  EXPECT_TRUE(testing::MatricesNear(Find(dict, "translation_x").x0, tx, 0.0));
  // Roll: rotation about nav x through the origin; psi = -e_x.
  EXPECT_EQ(Find(dict, "roll").x0[6], -1.0);
  EXPECT_EQ(Find(dict, "roll").x0[7], 0.0);
  EXPECT_EQ(Find(dict, "velocity_y").x0[4], 1.0);
  EXPECT_EQ(Find(dict, "landmark_2").dimension(), 3);
  EXPECT_EQ(Find(dict, "landmark_2").offset, 12);
  EXPECT_EQ(Find(dict, "landmark_2").landmark, 1);
}

TEST(GaugeDirections, YawOfATomNullSpaceIsTheDesignNullVector) {
  // The null direction that carries the first state's yaw error is the
  // rotation of the whole world of DESIGN.md, landmarks included.
  const TomInputs in(testing::PaperCase(2));
  const RankResult r = ComputeNumericalRank(in.DenseTimeVarying());
  const auto dict = GaugeDictionary(TwoLandmarks(), in.scenario.initial);
  const GaugeMembership m =
      Membership(Find(dict, "yaw"), r.null_space, r.null_axes, NullSpaceColumns::Of(TwoLandmarks()), kGaugeAngleTolerance);
  ASSERT_EQ(m.free_dimensions, 1);
  EXPECT_TRUE(testing::MatricesNear(m.directions.col(0), testing::YawNullVector(in.scenario), 1e-8));
  EXPECT_EQ(TwoLandmarks().ColumnName(12), "dm2_x");
}

TEST(GaugeDirections, TimeVaryingNullSpaceIsFullyNamed) {
  const TomInputs in(testing::PaperCase(2));
  const RankResult r = ComputeNumericalRank(in.DenseTimeVarying());
  const auto dict = GaugeDictionary(TwoLandmarks(), in.scenario.initial);
  const NullSpaceColumns columns = NullSpaceColumns::Of(TwoLandmarks());
  const NullSpaceDescription d = DescribeNullSpace(dict, r.null_space, r.null_axes, columns, kGaugeAngleTolerance);
  EXPECT_EQ(d.gauges,
            std::vector<std::string>({"translation_x", "translation_y", "translation_z", "yaw"}));
  EXPECT_TRUE(d.unexplained.empty());
  EXPECT_EQ(d.count(), r.nullity());
  EXPECT_FALSE(Membership(Find(dict, "roll"), r.null_space, r.null_axes, columns, kGaugeAngleTolerance).unobservable(Find(dict, "roll")));
  // Roll's first-state error (a x p0 = 100 m against 1 rad of tilt) is mostly
  // a translation: 0.01 rad from the null space, far above the tolerance.
  EXPECT_GT(Membership(Find(dict, "roll"), r.null_space, r.null_axes, columns, kGaugeAngleTolerance).max_angle_rad, 1e-3);
}

TEST(GaugeDirections, LeftoverNullDirectionsAreReportedAsUnexplained) {
  // Segment 1 of case 2 (one landmark, LOM): the translations plus a local
  // rotation about the vertical that leaves the velocity alone.
  const TomInputs in(testing::PaperCase(2));
  const Eigen::MatrixXd Q = PwcsLocalObservabilityMatrix(in.pwcs, 0, {});
  const RankResult r = ComputeNumericalRank(Q);
  StateLayout layout;
  layout.landmark_ids = {1};
  const auto dict = GaugeDictionary(layout, in.scenario.initial);
  const NullSpaceDescription d = DescribeNullSpace(dict, r.null_space, r.null_axes, NullSpaceColumns::Of(layout), kGaugeAngleTolerance);
  EXPECT_EQ(d.gauges, std::vector<std::string>({"translation_x", "translation_y", "translation_z"}));
  ASSERT_EQ(d.unexplained.size(), 1u);
  EXPECT_EQ(d.count(), r.nullity());
  EXPECT_EQ(d.Text().find("unexplained ["), d.Text().rfind("unexplained ["));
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
  const auto dict = GaugeDictionary(layout, s.initial);
  const NullSpaceDescription d = DescribeNullSpace(dict, r.null_space, r.null_axes, NullSpaceColumns::Of(layout), kGaugeAngleTolerance);
  EXPECT_EQ(d.gauges, std::vector<std::string>({"translation_x", "translation_y", "translation_z",
                                                "yaw", "landmark_9"}));
  EXPECT_TRUE(d.unexplained.empty());
  EXPECT_EQ(d.count(), 7);
  EXPECT_EQ(d.Text(), "translation_x, translation_y, translation_z, yaw, landmark_9 (3 axes)");
}

TEST(GaugeDirections, ManyLandmarkEntriesAreCountedInTheText) {
  // Thousands of never-seen landmarks or free depths (pixel flights) would
  // make the line unreadable: above six of a kind, the count and three names;
  // six or fewer keep their place among the others.
  NullSpaceDescription d;
  const auto add = [&d](const std::string& name, int dimension, bool landmark) {
    d.gauges.push_back(name);
    d.gauge_dimensions.push_back(dimension);
    d.gauge_is_landmark.push_back(landmark);
  };
  add("translation_x", 1, false);
  add("yaw", 1, false);
  for (int l = 1; l <= 10; ++l) add("landmark_" + std::to_string(l), 3, true);
  add("landmark_11", 2, true);
  for (int l = 20; l < 28; ++l) add("landmark_" + std::to_string(l) + "_depth", 1, true);
  d.unexplained = {"dv_x + 0.2 psi_y"};
  EXPECT_EQ(d.Text(),
            "translation_x, yaw, landmark_11 (2 axes), "
            "10 whole landmarks, 3 axes each (landmark_1, landmark_2, landmark_3, ...), "
            "8 landmark depths (landmark_20_depth, landmark_21_depth, landmark_22_depth, ...), "
            "unexplained [dv_x + 0.2 psi_y]");
  EXPECT_EQ(d.count(), 2 + 30 + 2 + 8 + 1);

  NullSpaceDescription few;
  d = few;
  add("translation_x", 1, false);
  add("landmark_1", 3, true);
  add("landmark_2_depth", 1, true);
  add("landmark_3", 3, true);
  add("yaw", 1, false);
  EXPECT_EQ(d.Text(), "translation_x, landmark_1 (3 axes), landmark_2_depth, landmark_3 (3 axes), yaw");
}

}  // namespace
}  // namespace obslam
