// Refine on pixel tracks of pinhole cameras (smoother_problem.h, pinhole):
// stereo and monocular flights from the exact start and from a prior draw
// converge to the truth within the noise, at a cost the pixel noise explains.

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/evaluation/benchmark_flights.h"
#include "obslam/solver/noise_consistency.h"
#include "obslam/solver/refine.h"
#include "refine_rounds.h"

namespace obslam {
namespace {

struct Outcome {
  SimulatedDataset simulated;
  RefineResult result;
  double position_rmse = 0.0;  // [m] over the keyframes
  double mean_position_nees = 0.0;  // e^T P^-1 e of the keyframe positions, averaged
  double cost_per_residual = 0.0;
};

// The swerving flight of benchmark_flights.h, forward cameras.
Outcome RefinePixels(bool stereo, bool exact_initial, double pixel_noise = 1.0, double outlier_fraction = 0.0,
                     bool reject_outliers = true) {
  const obslam::Scenario s =
      LoadScenarioFromString(evaluation::SwervePixelScenarioYaml(stereo, pixel_noise, outlier_fraction), "pixels.yaml")
          .value();
  SimulationOptions sim;
  sim.exact_initial = exact_initial;
  sim.seed = 3;
  Outcome out;
  out.simulated = SimulateDataset(s, sim).value();
  const SimulatedDataset& simulated = out.simulated;
  RefineOptions options;
  options.smoother.progress = false;
  options.reject_outlier_tracks = reject_outliers;
  StatusOr<RefineResult> r = Refine(simulated.dataset, options);
  EXPECT_TRUE(r.ok()) << r.status().message();
  out.result = std::move(r).value();
  std::map<TimeNs, Eigen::Vector3d> truth;
  for (const GroundTruthState& g : simulated.truth) truth[g.t_ns] = g.p_n;
  const SmootherProblem& p = *out.result.problem;
  EXPECT_TRUE(out.result.covariances.has_value()) << out.result.covariance_error;
  double sum = 0.0;
  double nees = 0.0;
  for (int k = 0; k < p.num_keyframes(); ++k) {
    const auto it = truth.find(p.keyframe_time(k));
    EXPECT_NE(it, truth.end());
    const Eigen::Vector3d e = p.State(k).p_n - it->second;
    sum += e.squaredNorm();
    if (out.result.covariances) {
      nees += e.dot(out.result.covariances->states[static_cast<std::size_t>(k)].topLeftCorner<3, 3>().ldlt().solve(e));
    }
  }
  out.position_rmse = std::sqrt(sum / p.num_keyframes());
  out.mean_position_nees = nees / p.num_keyframes();
  out.cost_per_residual = 2.0 * out.result.solve.final_cost / out.result.solve.residuals;

  return out;
}

// Converged, with residuals the pixel noise explains, the keyframe
// positions within their covariance (the mean NEES below chi-square(3)'s
// 99.9% point: the errors are one drift, strongly correlated over the
// keyframes), and nearly every track used.
void ExpectConsistent(const Outcome& o) {
  ASSERT_TRUE(o.result.solve.converged) << o.result.solve.termination;
  // Per residual, chi-square is (m - n) / m of 1 (n parameters, m residuals):
  // 0.92 stereo, 0.81 monocular (3 landmark coordinates on fewer pixels).
  EXPECT_GT(o.cost_per_residual, 0.75);
  EXPECT_LT(o.cost_per_residual, 1.05);
  EXPECT_LT(o.mean_position_nees, 16.3);
  const SmootherProblem& p = *o.result.problem;
  EXPECT_LT(p.untriangulated_tracks(), p.num_landmarks() * 15 / 100);
}

TEST(PixelRefine, StereoFromTheExactStartAndAPriorDraw) {
  ExpectConsistent(RefinePixels(true, true));
  ExpectConsistent(RefinePixels(true, false));
}

TEST(PixelRefine, MonocularFromTheExactStart) { ExpectConsistent(RefinePixels(false, true)); }

// Near-exact pixels: the model (projection, distortion, extrinsics, their
// Jacobians) is the simulator's, so the estimate meets the truth to what the
// IMU noise leaves (the monocular scale) — an error in any of them would not.
TEST(PixelRefine, NearExactPixelsGiveTheTrajectoryToMillimetres) {
  const Outcome stereo = RefinePixels(true, true, 0.01);
  ASSERT_TRUE(stereo.result.solve.converged);
  // 1.4 and 5.0 mm on two draws of the tracks (what the IMU noise leaves);
  // 57 mm at 1 px.
  EXPECT_LT(stereo.position_rmse, 0.01);
  const Outcome mono = RefinePixels(false, true, 0.01);
  ASSERT_TRUE(mono.result.solve.converged);
  EXPECT_LT(mono.position_rmse, 0.03);
}

// 10% outlier tracks (a constant 10-50 px offset each): after convergence the
// tracks the pixel noise does not explain are rejected — nearly all of them
// outliers; the outliers left are those a shifted landmark explains (short
// tracks, little motion) — the cost is the pixel noise's again, and the
// estimate is within 20% of the flight's without outliers (the same tracks
// and noise: pixel_track_simulator.h).
TEST(PixelRefine, OutlierTracksAreRejectedAfterConvergence) {
  const Outcome clean = RefinePixels(true, true);
  const Outcome kept = RefinePixels(true, true, 1.0, 0.1, /*reject_outliers=*/false);
  const Outcome rejected = RefinePixels(true, true, 1.0, 0.1);
  ASSERT_TRUE(clean.result.solve.converged);
  ASSERT_TRUE(rejected.result.solve.converged) << rejected.result.solve.termination;
  const std::set<int> outliers(rejected.simulated.outlier_track_ids.begin(),
                               rejected.simulated.outlier_track_ids.end());
  ASSERT_GT(outliers.size(), 20u);
  const std::vector<int>& rejected_ids = rejected.result.rejected_track_ids;
  int true_outliers = 0;
  for (int id : rejected_ids) true_outliers += outliers.count(id) > 0 ? 1 : 0;
  // Precision: the rejected are outliers (a consistent track has a 1e-3
  // chance); recall: most outliers go.
  EXPECT_GE(true_outliers, static_cast<int>(rejected_ids.size()) * 9 / 10);
  EXPECT_GT(true_outliers, static_cast<int>(outliers.size()) / 2);
  EXPECT_LT(rejected.position_rmse, 1.2 * clean.position_rmse + 0.005);
  // The outliers' residuals are what the cost holds without the rejection;
  // with it the cost is the pixel noise's again (ExpectConsistent).
  EXPECT_GT(kept.cost_per_residual, 2.0);
  EXPECT_GT(rejected.cost_per_residual, 0.75);
  EXPECT_LT(rejected.cost_per_residual, 1.05);
  EXPECT_LT(rejected.mean_position_nees, 16.3);
}

// Displaced tracks pull the solution, and the IMU's residuals with it, so
// the noise rounds solve without the clear outliers (chi-square above
// kClearOutlierChiSquare per degree of freedom) as they go: with dataset.yaml
// stating a third of the IMU noise, and 10% of the tracks displaced, the
// rounds end where they end without the displaced tracks, and no round after
// the rejection re-estimates the noise from an inflated start. Every track,
// the left-out ones included, is judged again at the final solution: the
// tracks rejected are those that fail it there (the borderline ones aside).
TEST(PixelRefine, TheNoiseRoundsLeaveOutClearOutliersAndTheFinalSolutionJudgesEveryTrack) {
  SimulationOptions sim;
  sim.exact_initial = true;
  sim.seed = 3;
  // An IMU noisy enough that its residuals are redundant next to the
  // camera's (with the flight's own, the camera's 10 Hz keyframes leave them
  // a redundancy of about 1: nothing to estimate).
  std::string yaml = evaluation::SwervePixelScenarioYaml(true, 1.0, 0.1);
  const std::string imu = "accel_noise: 0.01, gyro_noise_deg_s: 0.05";
  yaml.replace(yaml.find(imu), imu.size(), "accel_noise: 0.3, gyro_noise_deg_s: 1.5");
  const SimulatedDataset simulated = SimulateDataset(LoadScenarioFromString(yaml, "pixels.yaml").value(), sim).value();
  Dataset understated = simulated.dataset;
  understated.config.imu.accel_noise /= 3.0;
  understated.config.imu.gyro_noise /= 3.0;
  const std::set<int> displaced(simulated.outlier_track_ids.begin(), simulated.outlier_track_ids.end());
  RefineOptions options;
  options.smoother.progress = false;
  options.covariance = false;
  const RefineResult r = Refine(understated, options).value();
  const RefineResult clean = Refine(internal::WithoutTracks(understated, displaced), options).value();
  ASSERT_TRUE(r.solve.converged) << r.solve.termination;
  ASSERT_TRUE(clean.solve.converged) << clean.solve.termination;
  ASSERT_GE(clean.noise_rounds, 1);
  EXPECT_LE(r.noise_rounds, clean.noise_rounds + 1);
  const auto imu_scale = [](const RefineResult& x) {
    for (const auto& [group, scale] : x.noise_scales) {
      if (group == NoiseGroup::kImu) return scale;
    }
    return 1.0;
  };
  EXPECT_NEAR(imu_scale(r), imu_scale(clean), 0.1 * imu_scale(clean));

  // The test at the final solution, every track triangulated from it.
  Dataset weighted = understated;
  for (const auto& [group, scale] : r.noise_scales) ScaleNoise(group, scale, &weighted);
  const std::unique_ptr<SmootherProblem> all =
      SmootherProblem::Build(weighted, options.smoother, r.problem.get()).value();
  const internal::TrackTest at_solution = internal::OutlierTracks(*all);
  const std::set<int> rejected(r.rejected_track_ids.begin(), r.rejected_track_ids.end());
  // Every clear outlier there is rejected; the borderline ones may differ,
  // as the noise estimated again after the rejection moves the solution.
  for (int id : at_solution.Clear()) EXPECT_EQ(rejected.count(id), 1u) << "track " << id;
  std::vector<int> differ;
  std::set_symmetric_difference(rejected.begin(), rejected.end(), at_solution.outliers.begin(),
                                at_solution.outliers.end(), std::back_inserter(differ));
  EXPECT_LE(differ.size(), 2u);
  int displaced_rejected = 0;
  for (int id : rejected) displaced_rejected += displaced.count(id) > 0 ? 1 : 0;
  EXPECT_GT(displaced_rejected, static_cast<int>(displaced.size()) / 2);
}

// The monocular swerving flight from a prior draw of 10 cm/s and 3 deg: its
// strapdown INS drifts metres in the 12 s.
Dataset WidePriorMonocularSwerve() {
  std::string yaml = evaluation::SwervePixelScenarioYaml(false);
  const std::string prior = "velocity_var: 1.0e-4, attitude_var: 1.0e-4";
  yaml.replace(yaml.find(prior), prior.size(), "velocity_var: 1.0e-2, attitude_var: 3.0e-3");
  SimulationOptions sim;
  sim.seed = 3;
  return SimulateDataset(LoadScenarioFromString(yaml, "pixels.yaml").value(), sim).value().dataset;
}

// Tracks the initial trajectory cannot triangulate (a prior draw's strapdown
// INS drifts: they fall behind a camera or below the parallax threshold) are
// triangulated from the solution and solved with: the final problem holds
// every track that a build from its own solution triangulates, whether or not
// noise rounds or outlier rejection rebuild the problem on the way.
TEST(PixelRefine, TracksTheInitialTrajectoryCannotTriangulateJoinFromTheSolution) {
  const Dataset d = WidePriorMonocularSwerve();
  for (const bool stated_noise_no_rejection : {true, false}) {
    RefineOptions options;
    options.smoother.progress = false;
    options.covariance = false;
    // From the INS as it is: the filter's pass would triangulate them first.
    options.smoother.initialization = SmootherInitialization::kNone;
    if (stated_noise_no_rejection) {
      options.noise_model = NoiseModel::kStated;
      options.reject_outlier_tracks = false;
    }
    const std::unique_ptr<SmootherProblem> initial = SmootherProblem::Build(d, options.smoother).value();
    StatusOr<RefineResult> r = Refine(d, options);
    ASSERT_TRUE(r.ok()) << r.status().message();
    ASSERT_TRUE(r.value().solve.converged);
    const SmootherProblem& solved = *r.value().problem;
    const std::unique_ptr<SmootherProblem> again = SmootherProblem::Build(d, options.smoother, &solved).value();
    std::set<int> held(r.value().rejected_track_ids.begin(), r.value().rejected_track_ids.end());
    for (int l = 0; l < solved.num_landmarks(); ++l) held.insert(solved.landmark_id(l));
    EXPECT_GT(held.size(), static_cast<std::size_t>(initial->num_landmarks()))
        << "stated noise, no rejection: " << stated_noise_no_rejection;
    int left_out = 0;  // tracks the solution triangulates that the final problem does not hold
    for (int l = 0; l < again->num_landmarks(); ++l) left_out += held.count(again->landmark_id(l)) == 0 ? 1 : 0;
    EXPECT_EQ(left_out, 0) << "stated noise, no rejection: " << stated_noise_no_rejection;
  }
}

// Pixels noisier than dataset.yaml says fail the outlier test nearly all:
// that is the noise model, not the tracks, and nothing is rejected, in no
// round (a later one would contradict the warning).
void ExpectNothingRejectedAndSaid(const RefineResult& r) {
  ASSERT_TRUE(r.solve.converged);
  EXPECT_TRUE(r.rejected_track_ids.empty());
  const auto& w = r.warnings;
  EXPECT_TRUE(std::any_of(w.begin(), w.end(), [](const std::string& m) {
    return m.find("looks too small for these residuals; none rejected") != std::string::npos;
  }));
  EXPECT_FALSE(std::any_of(w.begin(), w.end(), [](const std::string& m) {
    return m.find("rejected as outliers") != std::string::npos || m.find("but stay in") != std::string::npos;
  }));
}

TEST(PixelRefine, AnUnderstatedPixelNoiseRejectsNothingAndSaysSo) {
  const obslam::Scenario s = LoadScenarioFromString(evaluation::SwervePixelScenarioYaml(true), "pixels.yaml").value();
  SimulationOptions sim;
  sim.exact_initial = true;
  sim.seed = 3;
  Dataset d = SimulateDataset(s, sim).value().dataset;
  d.config.camera.pixel_noise = 0.2;
  RefineOptions options;
  options.smoother.progress = false;
  options.covariance = false;
  StatusOr<RefineResult> r = Refine(d, options);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ExpectNothingRejectedAndSaid(r.value());
}

// The same while tracks join from the solution (TracksTheInitialTrajectory...'s
// flight, from the INS as it is, with the stated noise), which solves again:
// no round rejects any then either, and the tracks still join.
TEST(PixelRefine, AnUnderstatedPixelNoiseRejectsNothingWhileTracksJoin) {
  Dataset d = WidePriorMonocularSwerve();
  d.config.camera.pixel_noise = 0.2;
  RefineOptions options;
  options.smoother.progress = false;
  options.covariance = false;
  options.smoother.initialization = SmootherInitialization::kNone;
  options.noise_model = NoiseModel::kStated;
  const std::unique_ptr<SmootherProblem> initial = SmootherProblem::Build(d, options.smoother).value();
  StatusOr<RefineResult> r = Refine(d, options);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ExpectNothingRejectedAndSaid(r.value());
  const SmootherProblem& solved = *r.value().problem;
  EXPECT_GT(solved.num_landmarks(), initial->num_landmarks());
  const std::unique_ptr<SmootherProblem> again = SmootherProblem::Build(d, options.smoother, &solved).value();
  EXPECT_EQ(again->num_landmarks(), solved.num_landmarks());
}

}  // namespace
}  // namespace obslam
