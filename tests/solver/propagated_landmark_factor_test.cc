// The landmark factor of a camera epoch between keyframes (relative
// position, range/bearing/elevation): Jacobians against central differences
// on the manifold (bias included, away from the preintegration's
// linearisation bias), the pose model against the keyframe LandmarkFactor at
// ImuPreintegration::Predict's state, and the gauge directions its Jacobian
// cannot see (translation and yaw; a tilt moves gravity and is seen).

#include "obslam/solver/propagated_landmark_factor.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "cost_function_checker.h"
#include "obslam/solver/landmark_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"
#include "propagated_frame.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::BiasBlock;
using testing::Frame;
using testing::kGravity;
using testing::RandomFrame;

constexpr CameraModel kModels[] = {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation};
const Eigen::Vector3d kSigma(0.05, 0.02, 0.03);

// What the frame measures of f's landmark, moved off by `offset`.
Eigen::Vector3d Measured(CameraModel model, const Frame& f, const Eigen::Vector3d& offset) {
  const NavState x_t = f.delta->Predict(f.x_k, f.b, kGravity);
  return PredictMeasurement(model, x_t.C_nb.transpose() * (f.m_n - x_t.p_n)) + offset;
}

TEST(PropagatedLandmarkFactor, JacobiansMatchCentralDifferencesOnTheManifold) {
  std::mt19937 rng(41);
  const PinholeCamera camera = testing::EurocCam0();
  for (CameraModel model : kModels) {
    for (int trial = 0; trial < 20; ++trial) {
      Frame f = RandomFrame(camera, rng);
      const PropagatedLandmarkFactor factor(model, Measured(model, f, {0.04, -0.01, 0.02}), kSigma, f.delta, kGravity);
      NavStateBlock x = ToBlock(f.x_k);
      std::array<double, 6> b = BiasBlock(f.b);
      testing::ExpectJacobiansMatchCentralDifferences(factor, {x.data(), b.data(), f.m_n.data()}, 1e-5,
                                                      ToString(model) + " trial " + std::to_string(trial));
    }
  }
}

// The epoch's pose is the preintegration's prediction from keyframe k: the
// factor agrees with the keyframe landmark factor evaluated there.
TEST(PropagatedLandmarkFactor, SeesFromThePosePredictedByThePreintegration) {
  std::mt19937 rng(42);
  const PinholeCamera camera = testing::EurocCam0();
  for (CameraModel model : kModels) {
    for (int trial = 0; trial < 20; ++trial) {
      Frame f = RandomFrame(camera, rng);
      const Eigen::Vector3d offset(-0.03, 0.01, 0.02);
      const Eigen::Vector3d z = Measured(model, f, offset);
      NavStateBlock x = ToBlock(f.x_k);
      std::array<double, 6> b = BiasBlock(f.b);
      const double* propagated[3] = {x.data(), b.data(), f.m_n.data()};
      Eigen::Vector3d r;
      ASSERT_TRUE(PropagatedLandmarkFactor(model, z, kSigma, f.delta, kGravity).Evaluate(propagated, r.data(), nullptr));
      NavStateBlock x_t = ToBlock(f.delta->Predict(f.x_k, f.b, kGravity));
      const double* at_epoch[2] = {x_t.data(), f.m_n.data()};
      Eigen::Vector3d r_epoch;
      ASSERT_TRUE(LandmarkFactor(model, z, kSigma).Evaluate(at_epoch, r_epoch.data(), nullptr));
      EXPECT_TRUE(testing::MatricesNear(r, r_epoch, 1e-9)) << ToString(model) << " trial " << trial;
      EXPECT_TRUE(testing::MatricesNear(r, -offset.cwiseQuotient(kSigma), 1e-6)) << ToString(model) << " trial " << trial;
    }
  }
}

TEST(PropagatedLandmarkFactor, JacobianAnnihilatesTranslationAndYawButSeesTilt) {
  std::mt19937 rng(43);
  const PinholeCamera camera = testing::EurocCam0();
  for (CameraModel model : kModels) {
    for (int trial = 0; trial < 10; ++trial) {
      Frame f = RandomFrame(camera, rng);
      testing::ExpectSeesTiltButNotTranslationOrYaw<3>(
          PropagatedLandmarkFactor(model, Measured(model, f, Eigen::Vector3d::Zero()), kSigma, f.delta, kGravity), f,
          ToString(model) + " trial " + std::to_string(trial));
    }
  }
}

}  // namespace
}  // namespace obslam
