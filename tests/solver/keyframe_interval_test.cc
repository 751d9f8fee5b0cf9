// Keyframes apart from the camera frames (SmootherOptions::keyframe_interval_s):
// every pixel (and relative position) stays in the problem, the frames between keyframes see the
// state the IMU carries them to (the strapdown INS's, exactly), and refine
// on them meets the accuracy of a keyframe per frame with a quarter of the
// keyframes.

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/solver/refine.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {
namespace {

constexpr double kInterval = 0.35;  // [s]: every 4th frame of the 10 Hz camera

// The swerving stereo flight with `imu` replacing its IMU noise settings,
// and `extra` scenario lines.
SimulatedDataset Swerve(const std::string& imu, double pixel_noise, bool exact_initial, double outlier_fraction = 0.0,
                        const std::string& extra = "") {
  std::string yaml = evaluation::SwervePixelScenarioYaml(true, pixel_noise, outlier_fraction) + extra;
  const std::string stated = "accel_noise: 0.01, gyro_noise_deg_s: 0.05";
  yaml.replace(yaml.find(stated), stated.size(), imu);
  SimulationOptions sim;
  sim.exact_initial = exact_initial;
  sim.seed = 5;
  return SimulateDataset(LoadScenarioFromString(yaml, "pixels.yaml").value(), sim).value();
}

std::unique_ptr<SmootherProblem> BuildWith(const Dataset& d, double interval) {
  SmootherOptions options;
  options.progress = false;
  options.keyframe_interval_s = interval;
  StatusOr<std::unique_ptr<SmootherProblem>> p = SmootherProblem::Build(d, options);
  EXPECT_TRUE(p.ok()) << p.status().message();
  return std::move(p).value();
}

TEST(KeyframeInterval, FramesBetweenKeyframesKeepEveryPixelAndSeeTheInsState) {
  // Exact readings and start: the strapdown INS, the initial estimate, is
  // the true trajectory; the dataset then states a noise to weight by.
  Dataset d = Swerve("accel_noise: 0, gyro_noise_deg_s: 0", 0.0, true).dataset;
  d.config.imu.accel_noise = 0.01;
  d.config.imu.gyro_noise = 1e-3;
  d.config.camera.pixel_noise = 1.0;
  const std::unique_ptr<SmootherProblem> every = BuildWith(d, 0.0);
  const std::unique_ptr<SmootherProblem> spaced = BuildWith(d, kInterval);
  ASSERT_TRUE(every->frames().empty());
  EXPECT_EQ(spaced->num_observations(), every->num_observations());
  EXPECT_EQ(spaced->num_landmarks(), every->num_landmarks());
  EXPECT_LT(spaced->num_keyframes(), every->num_keyframes() / 3);
  // Keyframes the interval apart (the first IMU sample is one too), and
  // every camera epoch a keyframe or a frame.
  for (int k = 2; k < spaced->num_keyframes(); ++k) {
    EXPECT_GE(ToSeconds(spaced->keyframe_time(k) - spaced->keyframe_time(k - 1)), kInterval - 1e-6) << k;
  }
  EXPECT_EQ(spaced->num_keyframes() + static_cast<int>(spaced->frames().size()), every->num_keyframes());

  // A frame's state is the INS state at its time: the keyframe problem's.
  std::map<TimeNs, NavState> ins;
  for (int k = 0; k < every->num_keyframes(); ++k) ins[every->keyframe_time(k)] = every->State(k);
  std::size_t propagated = 0;
  for (const std::vector<SmootherProblem::PixelRay>& rays : spaced->pixel_rays()) {
    for (const SmootherProblem::PixelRay& ray : rays) {
      if (ray.frame < 0) continue;
      ++propagated;
      const NavState x = spaced->RayState(ray);
      const NavState& truth = ins.at(spaced->RayTime(ray));
      EXPECT_LT((x.p_n - truth.p_n).norm(), 1e-9 * (1.0 + truth.p_n.norm()));
      EXPECT_LT((x.v_n - truth.v_n).norm(), 1e-9 * (1.0 + truth.v_n.norm()));
      EXPECT_LT((x.C_nb - truth.C_nb).norm(), 1e-9);
    }
  }
  EXPECT_EQ(spaced->factors(FactorKind::kPropagatedObservation).size(), propagated);
  EXPECT_GT(propagated, spaced->factors(FactorKind::kLandmark).size());
  // ... and the pixels of exact data are where it projects the landmarks.
  for (ceres::ResidualBlockId id : spaced->factors(FactorKind::kPropagatedObservation)) {
    double r[2];
    ASSERT_TRUE(spaced->problem().EvaluateResidualBlock(id, false, nullptr, r, nullptr));
    EXPECT_LT(std::hypot(r[0], r[1]), 0.05);
  }
}

struct KeyframeRun {
  RefineResult result;
  std::map<TimeNs, double> error;  // |p - p_true| per keyframe [m]
};

bool Warns(const RefineResult& r, const std::string& text) {
  for (const std::string& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

KeyframeRun RefineWith(const SimulatedDataset& simulated, double interval) {
  RefineOptions options;
  options.smoother.progress = false;
  options.smoother.keyframe_interval_s = interval;
  StatusOr<RefineResult> r = Refine(simulated.dataset, options);
  EXPECT_TRUE(r.ok()) << r.status().message();
  KeyframeRun run{std::move(r).value(), {}};
  std::map<TimeNs, Eigen::Vector3d> truth;
  for (const GroundTruthState& g : simulated.truth) truth[g.t_ns] = g.p_n;
  const SmootherProblem& p = *run.result.problem;
  for (int k = 0; k < p.num_keyframes(); ++k) run.error[p.keyframe_time(k)] = (p.State(k).p_n - truth.at(p.keyframe_time(k))).norm();
  return run;
}

// Random-walk biases estimated (the factors' bias Jacobians, the tilted
// gauge block of the solve form), from a draw of the prior: the keyframes'
// positions are as accurate as with a keyframe per frame, at the same times.
TEST(KeyframeInterval, RefineMeetsTheAccuracyOfAKeyframePerFrame) {
  const SimulatedDataset simulated =
      Swerve("accel_noise: 0.01, gyro_noise_deg_s: 0.05, accel_bias_random_walk: 0.002, "
             "gyro_bias_random_walk_deg_s: 0.001",
             1.0, false);
  const KeyframeRun every = RefineWith(simulated, 0.0);
  const KeyframeRun spaced = RefineWith(simulated, kInterval);
  ASSERT_TRUE(every.result.solve.converged) << every.result.solve.termination;
  ASSERT_TRUE(spaced.result.solve.converged) << spaced.result.solve.termination;
  EXPECT_EQ(spaced.result.problem->bias_mode(), BiasMode::kRandomWalk);
  double sum_every = 0.0, sum_spaced = 0.0;
  for (const auto& [t, e] : spaced.error) {
    sum_every += every.error.at(t) * every.error.at(t);
    sum_spaced += e * e;
  }
  const double rmse_every = std::sqrt(sum_every / spaced.error.size());
  const double rmse_spaced = std::sqrt(sum_spaced / spaced.error.size());
  EXPECT_LT(rmse_spaced, 1.1 * rmse_every) << rmse_spaced << " m against " << rmse_every << " m";
  // The cost is the noise's: chi-square per residual (m - n) / m of 1, n
  // parameters for m residuals (0.86 with every frame a keyframe, fewer
  // parameters here).
  const double per_residual = 2.0 * spaced.result.solve.final_cost / spaced.result.solve.residuals;
  EXPECT_GT(per_residual, 0.85);
  EXPECT_LT(per_residual, 1.05);
  ASSERT_TRUE(spaced.result.covariances.has_value()) << spaced.result.covariance_error;
  // The IMU over the interval adds little to the pixels' noise: no warning.
  EXPECT_GT(spaced.result.frame_pose_noise.observations, 0u);
  EXPECT_LT(spaced.result.frame_pose_noise.median_share, kFramePoseNoiseShare);
  EXPECT_FALSE(Warns(spaced.result, "keyframe interval"));
}

// An IMU 30 times as noisy: over the interval its noise adds more than
// kFramePoseNoiseShare to the pixels' variance, and refine says so.
TEST(KeyframeInterval, RefineWarnsWhenTheImuNoiseOverTheIntervalIsNotSmall) {
  const SimulatedDataset simulated = Swerve("accel_noise: 0.3, gyro_noise_deg_s: 1.5", 1.0, true);
  const KeyframeRun spaced = RefineWith(simulated, kInterval);
  const FramePoseNoise& noise = spaced.result.frame_pose_noise;
  EXPECT_GT(noise.observations, 0u);
  EXPECT_GT(noise.median_share, kFramePoseNoiseShare);
  EXPECT_GE(noise.largest_share, noise.median_share);
  EXPECT_TRUE(Warns(spaced.result, "keyframe interval (0.35 s) takes the IMU between a keyframe and its frames as exact"));
  // A keyframe per frame: nothing to warn about.
  const KeyframeRun every = RefineWith(simulated, 0.0);
  EXPECT_EQ(every.result.frame_pose_noise.observations, 0u);
  EXPECT_FALSE(Warns(every.result, "keyframe interval"));
}

// Position fixes at 2 Hz, half of them at frames the interval would skip:
// the epochs they attach to stay keyframes, the filter initialises the solve
// (its epochs are the keyframes), and every fix is within an IMU period of
// its keyframe.
TEST(KeyframeInterval, EpochsPositionFixesAttachToStayKeyframes) {
  const SimulatedDataset simulated =
      Swerve("accel_noise: 0.01, gyro_noise_deg_s: 0.05", 1.0, false, 0.0, "gps: {rate_hz: 2, noise: 0.5}\n");
  ASSERT_FALSE(simulated.dataset.position_fixes.empty());
  const KeyframeRun run = RefineWith(simulated, kInterval);
  ASSERT_TRUE(run.result.solve.converged) << run.result.solve.termination;
  EXPECT_EQ(run.result.solve.initialization, SmootherInitialization::kFilter)
      << ToString(run.result.solve.initialization) << ": " << run.result.solve.initialization_note;
  const SmootherProblem& p = *run.result.problem;
  EXPECT_GT(p.frames().size(), 0u);
  // A fix at a frame makes that frame a keyframe, not a keyframe of its own
  // beside it.
  for (const SmootherProblem::PropagatedFrame& f : p.frames()) {
    EXPECT_GT(f.t_ns - p.keyframe_time(f.keyframe), SmootherProblem::kSimultaneousNs) << "frame at " << f.t_ns;
  }
  EXPECT_EQ(p.factors(FactorKind::kPositionFix).size(), simulated.dataset.position_fixes.size());
  for (const PositionFix& f : simulated.dataset.position_fixes) {
    int nearest = 0;
    for (int k = 1; k < p.num_keyframes(); ++k) {
      if (std::llabs(p.keyframe_time(k) - f.t_ns) < std::llabs(p.keyframe_time(nearest) - f.t_ns)) nearest = k;
    }
    EXPECT_LT(std::llabs(p.keyframe_time(nearest) - f.t_ns), FromSeconds(0.01)) << "fix at " << f.t_ns;
  }
}

// 10% displaced tracks: the noise rounds leave out the clear outliers with
// the pixels of their frames too, so the stated noise, which fits the other
// tracks, is kept.
TEST(KeyframeInterval, TheNoiseRoundsLeaveOutTheOutliersFramePixels) {
  const SimulatedDataset simulated = Swerve("accel_noise: 0.01, gyro_noise_deg_s: 0.05", 1.0, true, 0.1);
  const KeyframeRun run = RefineWith(simulated, kInterval);
  ASSERT_TRUE(run.result.solve.converged) << run.result.solve.termination;
  EXPECT_GT(run.result.rejected_track_ids.size(), simulated.outlier_track_ids.size() / 2);
  // Left in, the displaced frames' pixels took 5 rounds of camera and IMU
  // reweighting.
  EXPECT_LE(run.result.noise_rounds, 1);
  for (const auto& [group, scale] : run.result.noise_scales) {
    if (group == NoiseGroup::kCamera) {
      EXPECT_NEAR(scale, 1.0, 0.1);
    }
  }
}

TEST(KeyframeInterval, NegativeOrTooLongIntervalsAreRefused) {
  const Dataset pixels = Swerve("accel_noise: 0.01, gyro_noise_deg_s: 0.05", 1.0, true).dataset;
  SmootherOptions options;
  options.keyframe_interval_s = -0.1;
  StatusOr<std::unique_ptr<SmootherProblem>> p = SmootherProblem::Build(pixels, options);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("keyframe interval"), std::string::npos) << p.status().message();
  // Longer than the flight: one keyframe, said as such.
  options.keyframe_interval_s = 1e6;
  p = SmootherProblem::Build(pixels, options);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("leaves no keyframe after the first"), std::string::npos)
      << p.status().message();
}

// Relative positions at visual-inertial density (the dense room flight, 20
// Hz, about 46 landmarks in view), keyframes 0.25 s apart: every observation
// stays in the problem, an epoch's state is the strapdown INS's at its time,
// and refine meets the accuracy of a keyframe per epoch at the same times.
TEST(KeyframeInterval, RelativePositionsBetweenKeyframes) {
  const std::string yaml = evaluation::DenseRoomScenarioYaml(12.0, 150, 20.0);
  // Exact readings and start: the strapdown INS is the true trajectory; the
  // dataset then states a noise to weight by.
  std::string exact_yaml = yaml;
  const std::size_t imu = exact_yaml.find("imu: {");
  exact_yaml.replace(imu, exact_yaml.find('}', imu) + 1 - imu, "imu: {rate_hz: 200, accel_noise: 0, gyro_noise_deg_s: 0}");
  const std::string position_noise = "position_noise: 0.02";
  exact_yaml.replace(exact_yaml.find(position_noise), position_noise.size(), "position_noise: 0");
  SimulationOptions sim;
  sim.seed = 6;
  sim.exact_initial = true;
  Dataset exact = SimulateDataset(LoadScenarioFromString(exact_yaml, "dense.yaml").value(), sim).value().dataset;
  exact.config.imu.accel_noise = 0.01;
  exact.config.imu.gyro_noise = 1e-3;
  exact.config.camera.position_noise = 0.02;
  const std::unique_ptr<SmootherProblem> every = BuildWith(exact, 0.0);
  const std::unique_ptr<SmootherProblem> spaced = BuildWith(exact, 0.25);
  EXPECT_EQ(spaced->num_observations(), every->num_observations());
  EXPECT_LT(spaced->num_keyframes(), every->num_keyframes() / 4);
  EXPECT_GT(spaced->factors(FactorKind::kPropagatedObservation).size(), 3 * spaced->factors(FactorKind::kLandmark).size());
  std::map<TimeNs, NavState> ins;
  for (int k = 0; k < every->num_keyframes(); ++k) ins[every->keyframe_time(k)] = every->State(k);
  ASSERT_EQ(spaced->body_observations().size(), every->body_observations().size());
  for (const SmootherProblem::BodyObservation& o : spaced->body_observations()) {
    if (o.frame < 0) continue;
    const NavState x = spaced->EpochState(o.keyframe, o.frame);
    const NavState& truth = ins.at(spaced->frames()[static_cast<std::size_t>(o.frame)].t_ns);
    EXPECT_LT((x.p_n - truth.p_n).norm(), 1e-9 * (1.0 + truth.p_n.norm()));
    EXPECT_LT((x.C_nb - truth.C_nb).norm(), 1e-9);
  }
  // Each observation seen from the epoch it was made at: exact data, zero
  // residuals (an observation given another epoch's pose would be off by the
  // ~1 m/s motion over a frame).
  for (ceres::ResidualBlockId id : spaced->factors(FactorKind::kPropagatedObservation)) {
    double cost = 0.0;
    ASSERT_TRUE(spaced->problem().EvaluateResidualBlock(id, false, &cost, nullptr, nullptr));
    EXPECT_LT(cost, 1e-12);
  }

  sim.exact_initial = false;
  const SimulatedDataset simulated = SimulateDataset(LoadScenarioFromString(yaml, "dense.yaml").value(), sim).value();
  const KeyframeRun all = RefineWith(simulated, 0.0);
  const KeyframeRun apart = RefineWith(simulated, 0.25);
  ASSERT_TRUE(all.result.solve.converged) << all.result.solve.termination;
  ASSERT_TRUE(apart.result.solve.converged) << apart.result.solve.termination;
  EXPECT_EQ(apart.result.solve.initialization, SmootherInitialization::kFilter)
      << apart.result.solve.initialization_note;
  double sum_all = 0.0, sum_apart = 0.0;
  for (const auto& [t, e] : apart.error) {
    sum_all += all.error.at(t) * all.error.at(t);
    sum_apart += e * e;
  }
  EXPECT_LT(std::sqrt(sum_apart), 1.1 * std::sqrt(sum_all)) << std::sqrt(sum_apart / apart.error.size()) << " m against "
                                                            << std::sqrt(sum_all / apart.error.size()) << " m";
  const double per_residual = 2.0 * apart.result.solve.final_cost / apart.result.solve.residuals;
  EXPECT_GT(per_residual, 0.85);
  EXPECT_LT(per_residual, 1.05);
}

}  // namespace
}  // namespace obslam
