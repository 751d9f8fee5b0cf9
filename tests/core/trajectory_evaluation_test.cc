// Accuracy against ground truth (trajectory_evaluation.h): known errors give
// their RMSE, the 4-DoF alignment undoes a known yaw and translation, and the
// evaluation says what the truth does not cover.

#include "obslam/core/trajectory_evaluation.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "obslam/core/units.h"

namespace obslam {
namespace {

constexpr TimeNs kStepNs = 100'000'000;  // 0.1 s

// A climbing helix, 10 s at 10 Hz, with biases that grow linearly in time.
std::vector<GroundTruthState> Helix() {
  std::vector<GroundTruthState> states;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    GroundTruthState s;
    s.t_ns = k * kStepNs;
    s.p_n = Eigen::Vector3d(20.0 * std::cos(0.3 * t), 20.0 * std::sin(0.3 * t), 2.0 * t);
    s.v_n = Eigen::Vector3d(-6.0 * std::sin(0.3 * t), 6.0 * std::cos(0.3 * t), 2.0);
    s.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * t + 0.5 * kPi, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
    s.biases.accel = Eigen::Vector3d(0.01, -0.02, 0.03) * t;
    s.biases.gyro = Eigen::Vector3d(1e-4, 2e-4, -3e-4) * t;
    states.push_back(s);
  }
  return states;
}

Dataset HelixDataset() {
  Dataset d;
  d.groundtruth_states = Helix();
  d.landmarks = std::vector<LandmarkSpec>{{1, {30.0, 0.0, 0.0}, false}, {2, {0.0, 30.0, 5.0}, false},
                                          {3, {-30.0, 0.0, 10.0}, true}};
  return d;
}

// The truth at every second sample, moved by `g`.
TrajectoryEstimate TruthMovedBy(const Dataset& d, const YawTranslation& g) {
  const GroundTruth truth(*d.groundtruth_states);
  TrajectoryEstimate e;
  for (TimeNs t = 0; t <= 100 * kStepNs; t += 2 * kStepNs) {
    e.t_ns.push_back(t);
    e.states.push_back(g.Apply(truth.At(t)));
  }
  for (const LandmarkSpec& l : *d.landmarks) e.landmarks.push_back({l.id, g.Apply(l.m_n), l.known});
  return e;
}

YawTranslation Inverse(const YawTranslation& g) { return {-g.yaw_rad, -(g.R().transpose() * g.t_n)}; }

TEST(TrajectoryEvaluation, TheAlignmentUndoesAKnownYawAndTranslation) {
  const Dataset d = HelixDataset();
  const YawTranslation g{0.3, Eigen::Vector3d(5.0, -2.0, 1.0)};
  const TrajectoryEstimate e = TruthMovedBy(d, Inverse(g));
  const TruthEvaluation aligned = EvaluateAgainstTruth(d, e, /*align=*/true);
  ASSERT_TRUE(aligned.rmse.has_value());
  EXPECT_EQ(aligned.rmse->samples, 51);
  EXPECT_LT(aligned.rmse->position_m, 1e-9);
  EXPECT_LT(aligned.rmse->velocity_mps, 1e-9);
  EXPECT_LT(aligned.rmse->attitude_deg, 1e-6);
  ASSERT_TRUE(aligned.rmse->alignment.has_value());
  EXPECT_NEAR(aligned.rmse->alignment->yaw_rad, g.yaw_rad, 1e-12);
  EXPECT_LT((aligned.rmse->alignment->t_n - g.t_n).norm(), 1e-9);
  // The two estimated landmarks, by the same alignment; the surveyed one is not an estimate.
  ASSERT_TRUE(aligned.landmark_rmse_m.has_value());
  EXPECT_LT(*aligned.landmark_rmse_m, 1e-9);
  EXPECT_TRUE(aligned.note.empty());

  const TruthEvaluation as_is = EvaluateAgainstTruth(d, e, /*align=*/false);
  EXPECT_FALSE(as_is.rmse->alignment.has_value());
  EXPECT_GT(as_is.rmse->position_m, 5.0);
  EXPECT_NEAR(as_is.rmse->attitude_deg, g.yaw_rad * kRadToDeg, 1e-9);
  EXPECT_GT(*as_is.landmark_rmse_m, 5.0);
}

TEST(TrajectoryEvaluation, KnownErrorsGiveTheirRmse) {
  const Dataset d = HelixDataset();
  TrajectoryEstimate e = TruthMovedBy(d, YawTranslation{});
  const Eigen::Matrix3d C_err = Eigen::AngleAxisd(2.0 * kDegToRad, Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0).matrix();
  for (NavState& x : e.states) {
    x.p_n += Eigen::Vector3d(3.0, 4.0, 0.0);
    x.v_n += Eigen::Vector3d(0.0, 0.0, -0.5);
    x.C_nb = x.C_nb * C_err;
  }
  e.landmarks[0].m_n.x() += 2.0;
  e.landmarks[1].m_n.z() -= 2.0;
  e.landmarks[2].m_n.z() += 100.0;  // surveyed: not evaluated
  const TruthEvaluation r = EvaluateAgainstTruth(d, e, /*align=*/false);
  EXPECT_NEAR(r.rmse->position_m, 5.0, 1e-9);
  EXPECT_NEAR(r.rmse->velocity_mps, 0.5, 1e-9);
  EXPECT_NEAR(r.rmse->attitude_deg, 2.0, 1e-9);
  EXPECT_NEAR(*r.landmark_rmse_m, 2.0, 1e-9);
  // No biases estimated: none compared.
  EXPECT_FALSE(r.true_final_biases.has_value());
}

TEST(TrajectoryEvaluation, TheNoteSaysWhatTheTruthDoesNotCover) {
  const Dataset d = HelixDataset();
  TrajectoryEstimate e = TruthMovedBy(d, YawTranslation{});
  // Five more times after the truth's end at 10 s.
  for (int k = 1; k <= 5; ++k) {
    e.t_ns.push_back(100 * kStepNs + k * kStepNs);
    e.states.push_back(e.states.back());
  }
  const TruthEvaluation partial = EvaluateAgainstTruth(d, e, /*align=*/false);
  ASSERT_TRUE(partial.rmse.has_value());
  EXPECT_EQ(partial.rmse->samples, 51);
  EXPECT_LT(partial.rmse->position_m, 1e-12);
  EXPECT_NE(partial.note.find("RMSE over 51 of 56 estimate times"), std::string::npos) << partial.note;
  EXPECT_NE(partial.note.find("0.000-10.000 s"), std::string::npos) << partial.note;

  TrajectoryEstimate late;
  late.t_ns = {200 * kStepNs, 201 * kStepNs};
  late.states.resize(2);
  const TruthEvaluation none = EvaluateAgainstTruth(d, late, /*align=*/false);
  EXPECT_FALSE(none.rmse.has_value());
  EXPECT_FALSE(none.landmark_rmse_m.has_value());
  EXPECT_EQ(none.note.rfind("no RMSE", 0), 0u) << none.note;

  const TruthEvaluation no_truth = EvaluateAgainstTruth(Dataset{}, e, /*align=*/false);
  EXPECT_FALSE(no_truth.rmse.has_value());
  EXPECT_TRUE(no_truth.note.empty());
}

TEST(TrajectoryEvaluation, TheTrueBiasesAtTheEstimatesEndWhenTheTruthHasThem) {
  Dataset d = HelixDataset();
  TrajectoryEstimate e = TruthMovedBy(d, YawTranslation{});
  e.t_ns.back() = 95 * kStepNs + kStepNs / 2;  // between two truth samples: 9.55 s
  e.biases.assign(e.t_ns.size(), ImuBiases{});
  const TruthEvaluation r = EvaluateAgainstTruth(d, e, /*align=*/false);
  ASSERT_TRUE(r.true_final_biases.has_value());
  EXPECT_LT((r.true_final_biases->accel - Eigen::Vector3d(0.01, -0.02, 0.03) * 9.55).norm(), 1e-12);
  EXPECT_LT((r.true_final_biases->gyro - Eigen::Vector3d(1e-4, 2e-4, -3e-4) * 9.55).norm(), 1e-12);

  // Poses only (groundtruth.tum): no biases to compare with.
  Dataset poses_only;
  poses_only.groundtruth = std::vector<StampedPose>{};
  for (const GroundTruthState& s : *d.groundtruth_states) poses_only.groundtruth->push_back({s.t_ns, s.p_n, s.q_nb});
  const TruthEvaluation from_poses = EvaluateAgainstTruth(poses_only, e, /*align=*/false);
  EXPECT_TRUE(from_poses.rmse.has_value());
  EXPECT_FALSE(from_poses.true_final_biases.has_value());
}

}  // namespace
}  // namespace obslam
