#include "obslam/core/segments_trajectory.h"

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

SegmentsTrajectory PaperTrajectory() {
  NavState x0;
  x0.p_n = {0, 0, 100};
  x0.v_n = {0, 0.1, 0};
  return SegmentsTrajectory(x0, {{50.0, {0, 0, 9.81}}, {50.0, {0.1, 0, 9.81}}}, GravityNav(9.81));
}

TEST(SegmentsTrajectory, PaperTrajectoryClosedForm) {
  const SegmentsTrajectory t = PaperTrajectory();
  EXPECT_EQ(t.end_ns(), 100 * kNanosecondsPerSecond);
  // Level flight north at 0.1 m/s, then 0.1 m/s^2 east for 50 s.
  const NavState at_end = t.Sample(t.end_ns()).state;
  EXPECT_TRUE(testing::MatricesNear(at_end.p_n, Eigen::Vector3d(125, 10, 100), 1e-9));
  EXPECT_TRUE(testing::MatricesNear(at_end.v_n, Eigen::Vector3d(5, 0.1, 0), 1e-12));
  EXPECT_EQ(t.SegmentAt(0), 0);
  EXPECT_EQ(t.SegmentAt(50 * kNanosecondsPerSecond), 1);
  EXPECT_EQ(t.SegmentAt(t.end_ns()), 1);
}

TEST(SegmentsTrajectory, VelocityAndAccelerationAreDerivatives) {
  NavState x0;
  x0.p_n = {1, 2, 3};
  x0.v_n = {0.5, -0.3, 0.1};
  x0.C_nb = RotationFromRpy({0.1, 0.2, 0.3});
  const SegmentsTrajectory t(x0, {{1.5, {0.3, 0.1, 9.0}}, {2.0, {-1, 0, 10}}}, GravityNav(9.81));
  const TimeNs h = 1000;  // 1 us
  for (TimeNs time : {TimeNs{200'000'000}, TimeNs{1'499'999'000}, TimeNs{1'500'001'000},
                      TimeNs{3'000'000'000}}) {
    const TrajectorySample s = t.Sample(time);
    const TrajectorySample a = t.Sample(time - h), b = t.Sample(time + h);
    EXPECT_LT(((b.state.p_n - a.state.p_n) / 2e-6 - s.state.v_n).norm(), 1e-6);
    EXPECT_LT(((b.state.v_n - a.state.v_n) / 2e-6 - s.a_n).norm(), 1e-6);
    EXPECT_TRUE(testing::MatricesNear(s.f_n, s.a_n - GravityNav(9.81), 1e-15));
    EXPECT_TRUE(testing::MatricesNear(s.state.C_nb, x0.C_nb, 0.0));
  }
  // Continuous across the boundary.
  const TimeNs boundary = 1'500'000'000;
  EXPECT_LT((t.Sample(boundary - 1).state.p_n - t.Sample(boundary).state.p_n).norm(), 1e-8);
}

}  // namespace
}  // namespace obslam
