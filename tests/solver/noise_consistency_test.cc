// The variance factors of noise_consistency.h and refine's estimated noise
// model: the redundancies add up to the residuals minus the parameters, a
// noise model that fits gives factors consistent with 1, and a stated sigma a
// third of the true one is found (variance factor 9) and corrected.

#include "obslam/solver/noise_consistency.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "obslam/solver/refine.h"

namespace obslam {
namespace {

Dataset Simulated(std::uint64_t seed) {
  SimulationOptions options;
  options.seed = seed;
  return SimulateDataset(LoadScenario("paper-section-6").value(), options).value().dataset;
}

RefineResult RefineWith(const Dataset& d, NoiseModel model, bool covariance = false) {
  RefineOptions options;
  options.smoother.progress = false;
  options.covariance = covariance;
  options.noise_model = model;
  StatusOr<RefineResult> r = Refine(d, options);
  EXPECT_TRUE(r.ok()) << r.status().message();
  return std::move(r).value();
}

// Parameters the solver estimates: the tangent sizes of the free blocks.
int Parameters(const SmootherProblem& p) {
  std::vector<double*> blocks;
  p.problem().GetParameterBlocks(&blocks);
  int n = 0;
  for (double* b : blocks) {
    if (!p.problem().IsParameterBlockConstant(b)) n += p.problem().ParameterBlockTangentSize(b);
  }
  return n;
}

// |f - 1| within k standard deviations of the estimate, sqrt(2 / r).
void ExpectConsistentWithOne(const NoiseGroupFit& g, double k) {
  EXPECT_LE(std::abs(g.VarianceFactor() - 1.0), k * std::sqrt(2.0 / g.redundancy))
      << ToString(g.group) << ": factor " << g.VarianceFactor() << ", redundancy " << g.redundancy;
}

TEST(NoiseConsistency, RedundanciesAddUpToResidualsMinusParameters) {
  RefineResult r = RefineWith(Simulated(1), NoiseModel::kStated);
  ASSERT_TRUE(r.solve.converged);
  StatusOr<NoiseConsistency> fit = ComputeNoiseConsistency(r.problem.get());
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  ASSERT_EQ(fit.value().shift, 0.0);
  double redundancy = 0.0;
  int residuals = 0;
  for (const NoiseGroupFit& g : fit.value().groups) {
    EXPECT_GT(g.redundancy, 0.0) << ToString(g.group);
    EXPECT_LT(g.redundancy, g.residuals) << ToString(g.group);
    redundancy += g.redundancy;
    residuals += g.residuals;
  }
  // tr(A^-1 J^T J) = number of parameters.
  const int p = Parameters(*r.problem);
  EXPECT_EQ(residuals, r.solve.residuals);
  EXPECT_NEAR(redundancy, residuals - p, 1e-6 * residuals);
  ASSERT_NE(fit.value().Find(NoiseGroup::kImu), nullptr);
  ASSERT_NE(fit.value().Find(NoiseGroup::kCamera), nullptr);
}

TEST(NoiseConsistency, TheCovariancesFactorizationGivesTheSameFit) {
  RefineResult r = RefineWith(Simulated(5), NoiseModel::kStated, /*covariance=*/true);
  ASSERT_TRUE(r.covariances.has_value()) << r.covariance_error;
  ASSERT_TRUE(r.noise.has_value()) << r.noise_error;
  const NoiseConsistency alone = ComputeNoiseConsistency(r.problem.get()).value();
  ASSERT_EQ(alone.groups.size(), r.noise->groups.size());
  for (std::size_t i = 0; i < alone.groups.size(); ++i) {
    const NoiseGroupFit& a = alone.groups[i];
    const NoiseGroupFit& b = r.noise->groups[i];
    EXPECT_EQ(a.group, b.group);
    EXPECT_EQ(a.residuals, b.residuals);
    EXPECT_NEAR(a.chi_square, b.chi_square, 1e-9 * a.chi_square);
    EXPECT_NEAR(a.redundancy, b.redundancy, 1e-6 * a.redundancy) << ToString(a.group);
  }
}

TEST(NoiseConsistency, NoiseThatFitsGivesFactorsConsistentWithOneAndIsNotReweighted) {
  for (std::uint64_t seed : {2u, 3u}) {
    const RefineResult r = RefineWith(Simulated(seed), NoiseModel::kEstimated);
    ASSERT_TRUE(r.solve.converged);
    ASSERT_TRUE(r.noise.has_value()) << r.noise_error;
    for (NoiseGroup group : {NoiseGroup::kImu, NoiseGroup::kCamera}) {
      const NoiseGroupFit* g = r.noise->Find(group);
      ASSERT_NE(g, nullptr);
      ASSERT_GT(g->redundancy, kNoiseMinRedundancy);
      ExpectConsistentWithOne(*g, kNoiseSignificantSigmas);
    }
    EXPECT_EQ(r.noise_rounds, 0) << "seed " << seed;
    for (const auto& [group, scale] : r.noise_scales) EXPECT_EQ(scale, 1.0) << ToString(group);
  }
}

TEST(NoiseConsistency, FindsAndCorrectsAnImuNoiseStatedAThirdOfTheTrueOne) {
  Dataset d = Simulated(4);
  ScaleNoise(NoiseGroup::kImu, 1.0 / 3.0, &d);

  const RefineResult stated = RefineWith(d, NoiseModel::kStated);
  ASSERT_TRUE(stated.noise.has_value()) << stated.noise_error;
  // At the stated weights the factor is biased low (the over-weighted IMU
  // absorbs more of its residuals than the redundancy counts), but clearly
  // beyond the mismatch threshold, and warned.
  EXPECT_GT(stated.noise->Find(NoiseGroup::kImu)->VarianceFactor(), 2.0 * kNoiseMismatch);
  bool warned = false;
  for (const std::string& w : stated.warnings) warned |= w.find("the imu residuals are") != std::string::npos;
  EXPECT_TRUE(warned);

  const RefineResult estimated = RefineWith(d, NoiseModel::kEstimated);
  ASSERT_TRUE(estimated.solve.converged);
  ASSERT_TRUE(estimated.noise.has_value()) << estimated.noise_error;
  EXPECT_GT(estimated.noise_rounds, 0);
  double imu_scale = 0.0, camera_scale = 0.0;
  for (const auto& [group, scale] : estimated.noise_scales) {
    (group == NoiseGroup::kImu ? imu_scale : camera_scale) = scale;
  }
  EXPECT_NEAR(imu_scale, 3.0, 0.3);
  EXPECT_NEAR(camera_scale, 1.0, 0.1);
  EXPECT_LE(std::abs(estimated.noise->Find(NoiseGroup::kImu)->VarianceFactor() - 1.0), kNoiseSettled);
  ExpectConsistentWithOne(*estimated.noise->Find(NoiseGroup::kCamera), kNoiseSignificantSigmas);
}

TEST(NoiseConsistency, FindsACameraNoiseStatedAtHalfTheTrueOneAndLeavesTheImuBe) {
  Dataset d = Simulated(6);
  ScaleNoise(NoiseGroup::kCamera, 0.5, &d);
  const RefineResult r = RefineWith(d, NoiseModel::kEstimated);
  ASSERT_TRUE(r.solve.converged);
  ASSERT_TRUE(r.noise.has_value()) << r.noise_error;
  double imu_scale = 0.0, camera_scale = 0.0;
  for (const auto& [group, scale] : r.noise_scales) {
    (group == NoiseGroup::kImu ? imu_scale : camera_scale) = scale;
  }
  EXPECT_NEAR(camera_scale, 2.0, 0.1);
  EXPECT_NEAR(imu_scale, 1.0, 0.1);
  EXPECT_LE(std::abs(r.noise->Find(NoiseGroup::kCamera)->VarianceFactor() - 1.0), kNoiseSettled);
}

TEST(NoiseConsistency, ScaleNoiseScalesEverySigmaOfTheGroupOnly) {
  Dataset d = Simulated(1);
  d.config.camera.pixel_noise = 0.5;
  d.position_fixes.push_back({0, Eigen::Vector3d::Zero(), 2.0});
  const Dataset before = d;
  ScaleNoise(NoiseGroup::kImu, 2.0, &d);
  EXPECT_DOUBLE_EQ(d.config.imu.accel_noise, 2.0 * before.config.imu.accel_noise);
  EXPECT_DOUBLE_EQ(d.config.imu.gyro_noise, 2.0 * before.config.imu.gyro_noise);
  EXPECT_EQ(d.config.imu.accel_bias_random_walk, before.config.imu.accel_bias_random_walk);
  EXPECT_EQ(d.config.camera.range_noise, before.config.camera.range_noise);
  ScaleNoise(NoiseGroup::kCamera, 3.0, &d);
  EXPECT_DOUBLE_EQ(d.config.camera.range_noise, 3.0 * before.config.camera.range_noise);
  EXPECT_DOUBLE_EQ(d.config.camera.bearing_noise_rad, 3.0 * before.config.camera.bearing_noise_rad);
  EXPECT_DOUBLE_EQ(d.config.camera.elevation_noise_rad, 3.0 * before.config.camera.elevation_noise_rad);
  EXPECT_DOUBLE_EQ(d.config.camera.pixel_noise, 1.5);
  ScaleNoise(NoiseGroup::kPositionFix, 0.5, &d);
  EXPECT_DOUBLE_EQ(d.position_fixes.back().sigma, 1.0);
  ScaleNoise(NoiseGroup::kPriors, 10.0, &d);
  EXPECT_EQ(d.config.prior->position_var, before.config.prior->position_var);
}

}  // namespace
}  // namespace obslam
