// Change points of the nav-frame specific force (pwcs_segmentation.h): found
// where they are on noisy piecewise-constant signals, none on constant ones,
// and the nav-frame specific force of an IMU log along known attitudes.

#include "obslam/core/pwcs_segmentation.h"

#include <random>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"

namespace obslam {
namespace {

std::vector<SpecificForceSample> Noisy(const std::vector<std::pair<double, Eigen::Vector3d>>& segments, double rate_hz,
                                       double sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<SpecificForceSample> out;
  double t0 = 0.0;
  for (const auto& [duration, f] : segments) {
    for (int i = 0; i < static_cast<int>(duration * rate_hz); ++i) {
      out.push_back({FromSeconds(t0 + i / rate_hz), f + Eigen::Vector3d(g(rng), g(rng), g(rng))});
    }
    t0 += duration;
  }
  return out;
}

TEST(PwcsSegmentation, FindsTheChangePointsOfNoisySegments) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    std::vector<std::pair<double, Eigen::Vector3d>> truth;
    const int n = 2 + static_cast<int>(seed % 4);
    for (int j = 0; j < n; ++j) truth.push_back({5.0 + 10.0 * (u(rng) + 0.5), {u(rng), u(rng), 9.81 + 0.2 * u(rng)}});
    // Consecutive segments differ by at least 0.05 m/s^2 (5 sigma per sample).
    for (int j = 1; j < n; ++j) {
      if ((truth[j].second - truth[j - 1].second).norm() < 0.05) truth[j].second.x() += 0.1;
    }
    SegmentationOptions o;
    o.sigma = 0.01;
    const std::vector<FoundSegment> found = FindSpecificForceSegments(Noisy(truth, 100.0, 0.01, seed), o);
    ASSERT_EQ(found.size(), truth.size()) << "seed " << seed;
    double start = 0.0;
    for (int j = 0; j < n; ++j) {
      EXPECT_NEAR(ToSeconds(found[j].start_ns), start, 0.05) << "seed " << seed << " segment " << j;
      EXPECT_LT((found[j].mean_f_n - truth[j].second).norm(), 0.01) << "seed " << seed;
      start += truth[j].first;
    }
  }
}

TEST(PwcsSegmentation, ConstantForceIsOneSegment) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    SegmentationOptions o;
    o.sigma = 0.02;
    const auto found = FindSpecificForceSegments(Noisy({{60.0, {0.1, 0.0, 9.81}}}, 200.0, 0.02, seed), o);
    ASSERT_EQ(found.size(), 1u) << "seed " << seed;
    EXPECT_NEAR(found[0].duration_s, 60.0 - 1.0 / 200.0, 1e-9);
  }
}

TEST(PwcsSegmentation, SpecificForceInNavRotatesByTheCarriedAttitude) {
  // Turning at a constant rate about up: the body reading f_b = C^T f_n with
  // f_n constant must come back as f_n.
  const Eigen::Vector3d f_n(0.3, -0.1, 9.81);
  const Eigen::Vector3d omega_b(0.0, 0.0, 0.2);
  std::vector<ImuSample> imu;
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.01;
    imu.push_back({FromSeconds(t), omega_b, Exp(omega_b * t).transpose() * f_n});
  }
  // Keyframes every 0.5 s with their true attitude.
  std::vector<TimeNs> times;
  std::vector<Eigen::Matrix3d> C_nb;
  for (int k = 0; k <= 20; ++k) {
    times.push_back(FromSeconds(0.5 * k));
    C_nb.push_back(Exp(omega_b * 0.5 * k));
  }
  const std::vector<SpecificForceSample> out = SpecificForceInNav(imu, times, C_nb, {});
  ASSERT_EQ(out.size(), 1001u);
  double worst = 0.0;
  for (const SpecificForceSample& s : out) worst = std::max(worst, (s.f_n - f_n).norm());
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace obslam
