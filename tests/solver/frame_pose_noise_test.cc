// The IMU noise that the observations between keyframes leave out
// (solver/frame_pose_noise.h): the share of a factor's stated variance that
// the preintegration's noise adds, against a Monte Carlo of the readings'
// noise carried through the preintegration to the residual, for a pixel and
// for both landmark camera models.

#include "obslam/solver/frame_pose_noise.h"

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/propagated_landmark_factor.h"
#include "obslam/solver/propagated_reprojection_factor.h"
#include "propagated_frame.h"

namespace obslam {
namespace {

using testing::BiasBlock;
using testing::kGravity;

constexpr double kDt = 0.005;  // [s], 200 Hz
constexpr int kSamples = 60;   // 0.3 s
const ImuNoise kNoise{0.2, 0.02};

struct Reading {
  Eigen::Vector3d w, f;
};

std::shared_ptr<ImuPreintegration> Preintegrate(const std::vector<Reading>& readings, const ImuBiases& lin) {
  auto pre = std::make_shared<ImuPreintegration>(lin, kNoise);
  for (const Reading& r : readings) pre->Integrate(r.w, r.f, kDt);
  return pre;
}

// The factor `make` builds from a preintegration, evaluated at fixed blocks
// with the readings drawn again with the noise model's per-sample sigmas: the
// mean of |r|^2 / m over the draws, r exactly zero without noise.
template <typename Make>
double MonteCarloShare(const Make& make, const std::vector<Reading>& readings, const ImuBiases& lin,
                       const std::vector<const double*>& blocks, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const auto noisy = [&](double sigma) { return Eigen::Vector3d(sigma * n(rng), sigma * n(rng), sigma * n(rng)); };
  constexpr int kDraws = 3000;
  double sum = 0.0;
  int m = 0;
  for (int draw = 0; draw < kDraws; ++draw) {
    std::vector<Reading> drawn = readings;
    for (Reading& r : drawn) {
      r.w += noisy(kNoise.gyro_sigma);
      r.f += noisy(kNoise.accel_sigma);
    }
    const std::unique_ptr<ceres::CostFunction> factor = make(Preintegrate(drawn, lin));
    m = factor->num_residuals();
    Eigen::VectorXd r(m);
    EXPECT_TRUE(factor->Evaluate(blocks.data(), r.data(), nullptr));
    sum += r.squaredNorm();
  }
  return sum / (kDraws * m);
}

TEST(FramePoseNoise, IsTheVarianceTheReadingsNoiseAddsToTheResidual) {
  std::mt19937 rng(81);
  std::normal_distribution<double> g(0.0, 1.0);
  const PinholeCamera camera = testing::EurocCam0();
  int compared = 0;
  for (int trial = 0; trial < 3; ++trial) {
    NavState x_k;
    x_k.p_n = {5 * g(rng), 5 * g(rng), g(rng)};
    x_k.v_n = {2 * g(rng), 2 * g(rng), 0.3 * g(rng)};
    x_k.C_nb = Exp(Eigen::Vector3d(0.3 * g(rng), 0.3 * g(rng), 3 * g(rng)));
    const ImuBiases b{0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng)), 0.01 * Eigen::Vector3d(g(rng), g(rng), g(rng))};
    std::vector<Reading> readings;
    const Eigen::Vector3d w = 0.6 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    for (int i = 0; i < kSamples; ++i) {
      readings.push_back({w + 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng)),
                          x_k.C_nb.transpose() * -kGravity + Eigen::Vector3d(g(rng), g(rng), g(rng))});
    }
    const std::shared_ptr<ImuPreintegration> pre = Preintegrate(readings, b);
    const NavState x_t = pre->Predict(x_k, b, kGravity);
    // A landmark 3-8 m in front of the frame's camera.
    Eigen::Vector3d ray_c;
    ASSERT_TRUE(camera.Unproject({200.0 + 100.0 * trial, 150.0 + 60.0 * trial}, &ray_c));
    const Eigen::Vector3d m_n = x_t.p_n + x_t.C_nb * (camera.C_bc() * ((3.0 + 2.5 * trial) * ray_c) + camera.r_b());
    NavStateBlock x = ToBlock(x_k);
    std::array<double, 6> bias = BiasBlock(b);
    const std::vector<const double*> blocks = {x.data(), bias.data(), m_n.data()};

    Eigen::Vector2d uv;
    ASSERT_TRUE(camera.Project(camera.CameraFromBody(x_t.C_nb.transpose() * (m_n - x_t.p_n)), &uv));
    const auto pixel = [&](std::shared_ptr<const ImuPreintegration> delta) -> std::unique_ptr<ceres::CostFunction> {
      return std::make_unique<PropagatedReprojectionFactor>(camera, uv, 0.5, std::move(delta), kGravity);
    };
    std::vector<std::pair<std::string, std::function<std::unique_ptr<ceres::CostFunction>(
                                           std::shared_ptr<const ImuPreintegration>)>>>
        makes = {{"pixel", pixel}};
    for (CameraModel model : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
      const Eigen::Vector3d z = PredictMeasurement(model, x_t.C_nb.transpose() * (m_n - x_t.p_n));
      makes.push_back({ToString(model), [=](std::shared_ptr<const ImuPreintegration> delta) {
                         return std::unique_ptr<ceres::CostFunction>(std::make_unique<PropagatedLandmarkFactor>(
                             model, z, Eigen::Vector3d(0.01, 0.003, 0.003), std::move(delta), kGravity));
                       }});
    }
    for (const auto& [name, make] : makes) {
      const std::string what = name + ", trial " + std::to_string(trial);
      const std::optional<double> share = FramePoseNoiseShare(*make(pre), blocks.data());
      ASSERT_TRUE(share.has_value()) << what;
      const double monte_carlo = MonteCarloShare(make, readings, b, blocks, rng);
      // A share of order 1, where a wrong Jacobian or covariance would show.
      EXPECT_GT(monte_carlo, 0.05) << what;
      EXPECT_LT(monte_carlo, 20.0) << what;
      EXPECT_NEAR(*share / monte_carlo, 1.0, 0.1) << what << ": " << *share << " against " << monte_carlo;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 9);
}

TEST(FramePoseNoise, NoneForAFactorOfAKeyframe) {
  const ImuFactor imu(ImuPreintegration(ImuBiases{}, kNoise), kGravity);
  NavStateBlock x = ToBlock(NavState{});
  std::array<double, 6> b{};
  const double* blocks[] = {x.data(), x.data(), b.data()};
  EXPECT_FALSE(FramePoseNoiseShare(imu, blocks).has_value());
}

}  // namespace
}  // namespace obslam
