#include "obslam/core/spline_trajectory.h"

#include <cmath>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

// A smooth figure-eight with turning, pitching and rolling attitude.
StampedPose Truth(double t) {
  StampedPose p;
  p.t_ns = FromSeconds(t);
  p.p_n = {10 * std::sin(0.3 * t), 5 * std::sin(0.6 * t), 2 + 0.5 * std::cos(0.2 * t)};
  p.q_nb = Eigen::Quaterniond(RotationFromRpy({0.2 * std::sin(0.5 * t), 0.1 * std::cos(0.4 * t), 0.3 * t}));
  return p;
}

std::vector<StampedPose> Poses(double rate_hz, double duration, double jitter_s = 0.0) {
  std::vector<StampedPose> out;
  for (int k = 0; k * (1.0 / rate_hz) <= duration; ++k) {
    const double t = k / rate_hz + (k % 2 == 1 ? jitter_s : 0.0);
    out.push_back(Truth(t));
  }
  return out;
}

TEST(SplineTrajectory, PassesThroughUniformPoses) {
  const std::vector<StampedPose> poses = Poses(40, 10);
  const SplineTrajectory s = SplineTrajectory::FromPoses(poses, GravityNav(9.81)).value();
  EXPECT_EQ(s.knot_interval_ns(), 25'000'000);
  EXPECT_EQ(s.start_ns(), 0);
  EXPECT_EQ(s.end_ns(), poses.back().t_ns);
  for (const StampedPose& p : poses) {
    const NavState x = s.Sample(p.t_ns).state;
    EXPECT_LT((x.p_n - p.p_n).norm(), 1e-9);
    EXPECT_LT(Log(x.C_nb.transpose() * p.q_nb.toRotationMatrix()).norm(), 1e-10);
  }
  // Between knots it stays close to the smooth truth (O(D^4) for position).
  const NavState mid = s.Sample(FromSeconds(5.0125)).state;
  EXPECT_LT((mid.p_n - Truth(5.0125).p_n).norm(), 1e-5);
}

TEST(SplineTrajectory, DerivativesAreConsistent) {
  const SplineTrajectory s = SplineTrajectory::FromPoses(Poses(20, 8), GravityNav(9.81)).value();
  const TimeNs h = 10'000;  // 10 us
  for (double t : {0.5, 2.0123, 3.05, 7.3}) {
    const TimeNs tn = FromSeconds(t);
    const TrajectorySample x = s.Sample(tn);
    const TrajectorySample a = s.Sample(tn - h), b = s.Sample(tn + h);
    const double dt = 2 * ToSeconds(h);
    EXPECT_LT(((b.state.p_n - a.state.p_n) / dt - x.state.v_n).norm(), 1e-6);
    EXPECT_LT(((b.state.v_n - a.state.v_n) / dt - x.a_n).norm(), 1e-5);
    const Eigen::Vector3d omega = Log(a.state.C_nb.transpose() * b.state.C_nb) / dt;
    EXPECT_LT((omega - x.omega_b).norm(), 1e-6) << "t = " << t;
    EXPECT_TRUE(testing::MatricesNear(x.f_n, x.a_n - GravityNav(9.81), 1e-12));
  }
}

TEST(SplineTrajectory, AccelerationAndRateAreContinuousAtKnots) {
  const SplineTrajectory s = SplineTrajectory::FromPoses(Poses(10, 6), GravityNav(9.81)).value();
  for (double t : {1.0, 2.0, 3.7}) {
    const TimeNs knot = FromSeconds(std::round(t * 10) / 10);
    const TrajectorySample before = s.Sample(knot - 1), after = s.Sample(knot);
    EXPECT_LT((before.a_n - after.a_n).norm(), 1e-6);
    EXPECT_LT((before.omega_b - after.omega_b).norm(), 1e-6);
  }
}

TEST(SplineTrajectory, ResamplesNonUniformPoses) {
  const std::vector<StampedPose> poses = Poses(50, 4, 0.002);  // odd poses 2 ms late
  const SplineTrajectory s = SplineTrajectory::FromPoses(poses, GravityNav(9.81)).value();
  for (std::size_t k = 0; k < poses.size(); k += 7) {
    EXPECT_LT((s.Sample(std::min(poses[k].t_ns, s.end_ns())).state.p_n - poses[k].p_n).norm(), 1e-3);
  }
}

TEST(SplineTrajectory, RejectsTooFewOrUnorderedPoses) {
  std::vector<StampedPose> poses = Poses(10, 0.25);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_FALSE(SplineTrajectory::FromPoses(poses, GravityNav(9.81)).ok());
  poses = Poses(10, 1);
  std::swap(poses[2], poses[3]);
  const auto r = SplineTrajectory::FromPoses(poses, GravityNav(9.81));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("increase"), std::string::npos);
}

}  // namespace
}  // namespace obslam
