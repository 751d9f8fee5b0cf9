// The pixel factors of a frame between keyframes, xyz and inverse depth:
// Jacobians against central differences on the manifold (bias included,
// away from the preintegration's linearisation bias), the pose model against
// ImuPreintegration::Predict, the inverse-depth factors against the xyz one
// at the same point, and the gauge directions the Jacobian cannot see
// (translation and yaw; a tilt moves gravity and is seen).

#include "obslam/solver/propagated_reprojection_factor.h"

#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/inverse_depth_factor.h"
#include "obslam/solver/propagated_inverse_depth_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/reprojection_factor.h"
#include "cost_function_checker.h"
#include "propagated_frame.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::AnchorFor;
using testing::Anchor;
using testing::BiasBlock;
using testing::EurocCam0;
using testing::Frame;
using testing::kGravity;
using testing::RandomFrame;

TEST(PropagatedReprojectionFactor, JacobiansMatchCentralDifferencesOnTheManifold) {
  std::mt19937 rng(31);
  const PinholeCamera camera = EurocCam0();
  for (int trial = 0; trial < 30; ++trial) {
    Frame f = RandomFrame(camera, rng);
    const PropagatedReprojectionFactor factor(camera, f.uv + Eigen::Vector2d(2.1, -1.4), 1.3, f.delta, kGravity);
    NavStateBlock x = ToBlock(f.x_k);
    std::array<double, 6> b = BiasBlock(f.b);
    testing::ExpectJacobiansMatchCentralDifferences(factor, {x.data(), b.data(), f.m_n.data()}, 1e-5,
                                                    "trial " + std::to_string(trial));
  }
}

// The frame's pose is the preintegration's prediction from keyframe k: the
// factor agrees with the keyframe reprojection factor evaluated there.
TEST(PropagatedReprojectionFactor, SeesFromThePosePredictedByThePreintegration) {
  std::mt19937 rng(32);
  const PinholeCamera camera = EurocCam0();
  for (int trial = 0; trial < 20; ++trial) {
    Frame f = RandomFrame(camera, rng);
    const Eigen::Vector2d measured = f.uv + Eigen::Vector2d(-3.0, 0.5);
    NavStateBlock x = ToBlock(f.x_k);
    std::array<double, 6> b = BiasBlock(f.b);
    const double* propagated[3] = {x.data(), b.data(), f.m_n.data()};
    Eigen::Vector2d r;
    ASSERT_TRUE(PropagatedReprojectionFactor(camera, measured, 0.7, f.delta, kGravity).Evaluate(propagated, r.data(), nullptr));
    NavStateBlock x_t = ToBlock(f.delta->Predict(f.x_k, f.b, kGravity));
    const double* at_frame[2] = {x_t.data(), f.m_n.data()};
    Eigen::Vector2d r_frame;
    ASSERT_TRUE(ReprojectionFactor(camera, measured, 0.7).Evaluate(at_frame, r_frame.data(), nullptr));
    EXPECT_TRUE(testing::MatricesNear(r, r_frame, 1e-9)) << "trial " << trial;
    EXPECT_TRUE(testing::MatricesNear(r, Eigen::Vector2d(3.0, -0.5) / 0.7, 1e-6)) << "trial " << trial;
  }
}

TEST(PropagatedReprojectionFactor, JacobianAnnihilatesTranslationAndYawButSeesTilt) {
  std::mt19937 rng(33);
  const PinholeCamera camera = EurocCam0();
  for (int trial = 0; trial < 10; ++trial) {
    Frame f = RandomFrame(camera, rng);
    testing::ExpectSeesTiltButNotTranslationOrYaw<2>(PropagatedReprojectionFactor(camera, f.uv, 1.0, f.delta, kGravity),
                                                     f, "trial " + std::to_string(trial));
  }
}

TEST(PropagatedInverseDepthFactor, JacobiansMatchCentralDifferencesOnTheManifold) {
  std::mt19937 rng(34);
  const PinholeCamera camera = EurocCam0();
  for (int trial = 0; trial < 30; ++trial) {
    Frame f = RandomFrame(camera, rng);
    Anchor a = AnchorFor(camera, f.m_n, rng);
    const PropagatedPixel pixel{&camera, &camera, f.uv + Eigen::Vector2d(1.7, 2.2), 1.2, f.delta, kGravity};
    NavStateBlock x = ToBlock(f.x_k);
    std::array<double, 6> b = BiasBlock(f.b);
    testing::ExpectJacobiansMatchCentralDifferences(PropagatedInverseDepthFactor(pixel),
                                                    {a.x_a.data(), x.data(), b.data(), a.lambda.data()}, 1e-5,
                                                    "trial " + std::to_string(trial));
    // The frame after the anchor keyframe itself: m_n in x_k's camera.
    std::array<double, 3> lambda_k;
    if (!ToInverseDepth(f.x_k, camera, f.m_n, lambda_k.data())) continue;
    testing::ExpectJacobiansMatchCentralDifferences(PropagatedInverseDepthAnchorFactor(pixel),
                                                    {x.data(), b.data(), lambda_k.data()}, 1e-5,
                                                    "anchor, trial " + std::to_string(trial));
  }
}

// The same point in inverse depth and in xyz gives the same residual, from
// another anchor and from the frame's own keyframe.
TEST(PropagatedInverseDepthFactor, AgreesWithTheXyzFactorAtTheSamePoint) {
  std::mt19937 rng(35);
  const PinholeCamera camera = EurocCam0();
  int anchored_at_k = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Frame f = RandomFrame(camera, rng);
    Anchor a = AnchorFor(camera, f.m_n, rng);
    const Eigen::Vector2d measured = f.uv + Eigen::Vector2d(-2.5, 1.0);
    NavStateBlock x = ToBlock(f.x_k);
    std::array<double, 6> b = BiasBlock(f.b);
    const double* xyz[3] = {x.data(), b.data(), f.m_n.data()};
    Eigen::Vector2d r_xyz;
    ASSERT_TRUE(PropagatedReprojectionFactor(camera, measured, 0.9, f.delta, kGravity).Evaluate(xyz, r_xyz.data(), nullptr));
    const PropagatedPixel pixel{&camera, &camera, measured, 0.9, f.delta, kGravity};
    const double* other[4] = {a.x_a.data(), x.data(), b.data(), a.lambda.data()};
    Eigen::Vector2d r;
    ASSERT_TRUE(PropagatedInverseDepthFactor(pixel).Evaluate(other, r.data(), nullptr));
    EXPECT_TRUE(testing::MatricesNear(r, r_xyz, 1e-7)) << "trial " << trial;
    std::array<double, 3> lambda_k;
    if (!ToInverseDepth(f.x_k, camera, f.m_n, lambda_k.data())) continue;
    ++anchored_at_k;
    const double* own[3] = {x.data(), b.data(), lambda_k.data()};
    ASSERT_TRUE(PropagatedInverseDepthAnchorFactor(pixel).Evaluate(own, r.data(), nullptr));
    EXPECT_TRUE(testing::MatricesNear(r, r_xyz, 1e-7)) << "anchor, trial " << trial;
  }
  EXPECT_GT(anchored_at_k, 0);
}

}  // namespace
}  // namespace obslam
