// Marginal covariances against the dense inverse (or pseudo-inverse) of the
// information matrix of the problem as posed, on a short flight.

#include "obslam/solver/marginal_covariance.h"

#include <cmath>

#include <ceres/crs_matrix.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/simulation.h"
#include "obslam/core/so3.h"
#include "obslam/core/tum_io.h"
#include "obslam/solver/batch_smoother.h"
#include "absolute_factor_flights.h"
#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/refine.h"
#include "test_utils.h"

namespace obslam {
namespace {

// A short flight: the paper's (attitude held) or, for estimating biases, a
// turning, rolling flight through a spline, where the accelerometer bias is
// separable from the tilt.
Scenario ShortFlight(const char* scenario, bool turning) {
  Scenario s = LoadScenario(scenario).value();
  for (auto& seg : s.trajectory.segments) seg.duration_s = 2.0;
  s.imu.accel_bias_random_walk = 0.003;
  s.imu.gyro_bias_random_walk = 1e-4;
  if (!turning) return s;
  std::vector<StampedPose> poses;
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.05 * k;
    poses.push_back({FromSeconds(t), {20 * std::sin(0.3 * t), 10 * t, 100 + std::sin(t)},
                     Eigen::Quaterniond(RotationFromRpy({0.3 * std::sin(1.3 * t), 0.2 * std::cos(t), 0.8 * t}))});
  }
  const std::string path = ::testing::TempDir() + "/obslam_turning_flight.tum";
  EXPECT_TRUE(WriteTum(path, poses).ok());
  s.trajectory.kind = TrajectorySpec::Kind::kTum;
  s.trajectory.pose_file = path;
  s.visibility.reset();
  s.camera.fov_half_angle_rad = 1.5;
  s.camera.mount_axis_b = {0, 0, -1};
  s.landmarks = {{1, {0, 10, 0}, false}, {2, {10, 20, 0}, false}, {3, {-10, 30, 0}, false}, {4, {5, 35, 0}, false}};
  return s;
}

std::unique_ptr<SmootherProblem> SolvedShortFlight(GaugeMode gauge, BiasMode biases, const char* scenario) {
  const Scenario s = ShortFlight(scenario, biases != BiasMode::kNone);
  const SimulatedDataset sim = SimulateDataset(s, {}).value();
  SmootherOptions options;
  options.progress = false;
  options.gauge = gauge;
  options.biases = biases;
  std::unique_ptr<SmootherProblem> p = SmootherProblem::Build(sim.dataset, options).value();
  EXPECT_TRUE(Solve(options, p.get()).converged);
  return p;
}

// Dense H^{-1} (or H^+) of the problem as posed, over states, free biases, free landmarks.
struct Dense {
  Eigen::MatrixXd cov;
  std::vector<int> state_offset, landmark_offset;
  int bias_offset = -1;
};
Dense DenseCovariance(SmootherProblem* p, bool pseudo_inverse) {
  Dense d;
  ceres::Problem::EvaluateOptions eval;
  int offset = 0;
  for (int k = 0; k < p->num_keyframes(); ++k) {
    eval.parameter_blocks.push_back(p->state_block(k));
    d.state_offset.push_back(offset);
    offset += p->problem().ParameterBlockTangentSize(p->state_block(k));
  }
  if (!p->problem().IsParameterBlockConstant(p->bias_block(0))) {
    d.bias_offset = offset;
    for (int b = 0; b < p->num_bias_blocks(); ++b) {
      eval.parameter_blocks.push_back(p->bias_block(b));
      offset += 6;
    }
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    const bool held = p->landmark_known(l);
    d.landmark_offset.push_back(held ? -1 : offset);
    if (held) continue;
    eval.parameter_blocks.push_back(p->landmark_block(l));
    offset += 3;
  }
  ceres::CRSMatrix crs;
  p->problem().Evaluate(eval, nullptr, nullptr, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[static_cast<std::size_t>(r)]; i < crs.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      J(r, crs.cols[static_cast<std::size_t>(i)]) = crs.values[static_cast<std::size_t>(i)];
    }
  }
  // From the SVD of J itself, not of J^T J (whose condition is squared):
  // H^{-1} = V S^-2 V^T, and H^+ the same over the nonzero singular values.
  Eigen::BDCSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  Eigen::VectorXd inv2 = Eigen::VectorXd::Zero(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (!pseudo_inverse || s[i] > 1e-9 * s[0]) inv2[i] = 1.0 / (s[i] * s[i]);
  }
  d.cov = svd.matrixV() * inv2.asDiagonal() * svd.matrixV().transpose();
  return d;
}

double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

TEST(MarginalCovariance, PriorGaugeMatchesTheDenseInverse) {
  for (BiasMode biases : {BiasMode::kNone, BiasMode::kConstant, BiasMode::kRandomWalk}) {
    auto p = SolvedShortFlight(GaugeMode::kPrior, biases, "paper-section-6");
    const MarginalCovariances m = ComputeMarginalCovariances(p.get()).value();
    const Dense d = DenseCovariance(p.get(), false);
    double worst = 0.0;
    for (int k = 0; k < p->num_keyframes(); k += 7) {
      const int o = d.state_offset[static_cast<std::size_t>(k)];
      worst = std::max(worst, RelativeError(m.states[static_cast<std::size_t>(k)], d.cov.block(o, o, 9, 9)));
    }
    for (int l = 0; l < p->num_landmarks(); ++l) {
      const int o = d.landmark_offset[static_cast<std::size_t>(l)];
      worst = std::max(worst, RelativeError(m.landmarks[static_cast<std::size_t>(l)], d.cov.block(o, o, 3, 3)));
    }
    if (d.bias_offset >= 0) {
      worst = std::max(worst, RelativeError(m.biases[0], d.cov.block(d.bias_offset, d.bias_offset, 6, 6)));
    }
    // The reference (SVD of J) is accurate to ~1e-10; the selected inverse
    // works on the Cholesky factor of J^T J, whose condition (~1e13 here: the
    // IMU factors' stiffness) costs digits: measured 2e-6 to 4e-4.
    EXPECT_LT(worst, 1e-3) << ToString(biases);
    EXPECT_EQ(m.gauge, CovarianceGauge(p.get()));
    EXPECT_NE(m.gauge.find("first-state prior"), std::string::npos);
  }
}

TEST(MarginalCovariance, FixedGaugeHoldsTheFirstPositionAndYaw) {
  auto p = SolvedShortFlight(GaugeMode::kFixed, BiasMode::kNone, "paper-case-2");
  const MarginalCovariances m = ComputeMarginalCovariances(p.get()).value();
  const Dense d = DenseCovariance(p.get(), false);  // x_0 has the 5-dim held manifold
  // x_0: dp and psi_z have no variance; the rest matches the dense inverse.
  EXPECT_EQ((m.states[0].block<3, 3>(0, 0).norm()), 0.0);
  EXPECT_EQ(m.states[0](8, 8), 0.0);
  EXPECT_LT(RelativeError(m.states[0].block<5, 5>(3, 3), d.cov.block(0, 0, 5, 5)), 1e-4);
  const int o = d.state_offset[50];
  EXPECT_LT(RelativeError(m.states[50], d.cov.block(o, o, 9, 9)), 1e-4);
}

TEST(MarginalCovariance, FreeGaugeIsThePseudoInverse) {
  auto p = SolvedShortFlight(GaugeMode::kFree, BiasMode::kNone, "paper-case-2");
  const MarginalCovariances m = ComputeMarginalCovariances(p.get()).value();
  const Dense d = DenseCovariance(p.get(), true);
  double worst = 0.0;
  for (int k = 0; k < p->num_keyframes(); k += 9) {
    const int o = d.state_offset[static_cast<std::size_t>(k)];
    worst = std::max(worst, RelativeError(m.states[static_cast<std::size_t>(k)], d.cov.block(o, o, 9, 9)));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    const int o = d.landmark_offset[static_cast<std::size_t>(l)];
    worst = std::max(worst, RelativeError(m.landmarks[static_cast<std::size_t>(l)], d.cov.block(o, o, 3, 3)));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_NE(m.gauge.find("pseudo-inverse"), std::string::npos);
}

TEST(MarginalCovariance, CrossCovariancesMatchTheDenseInverseInEveryGauge) {
  for (GaugeMode gauge : {GaugeMode::kPrior, GaugeMode::kFixed, GaugeMode::kFree}) {
    auto p = SolvedShortFlight(gauge, BiasMode::kNone, "paper-case-2");
    ASSERT_EQ(p->num_landmarks(), 2);
    CrossCovarianceOptions options;
    options.cross_landmarks = {1, 0};
    const MarginalCovariances m = ComputeMarginalCovariances(p.get(), 2, options).value();
    const Dense d = DenseCovariance(p.get(), gauge == GaugeMode::kFree);
    ASSERT_EQ(m.state_landmark.size(), 2u);
    double worst = 0.0;
    for (std::size_t i = 0; i < 2; ++i) {
      const int l = options.cross_landmarks[i];
      const int ol = d.landmark_offset[static_cast<std::size_t>(l)];
      // The fixed gauge's first state has the 5-dim held tangent in the reference.
      for (int k = gauge == GaugeMode::kFixed ? 1 : 0; k < p->num_keyframes(); k += 5) {
        const int o = d.state_offset[static_cast<std::size_t>(k)];
        worst = std::max(worst, RelativeError(m.state_landmark[i][static_cast<std::size_t>(k)], d.cov.block(o, ol, 9, 3)));
      }
      for (std::size_t i2 = 0; i2 < 2; ++i2) {
        const int o2 = d.landmark_offset[static_cast<std::size_t>(options.cross_landmarks[i2])];
        worst = std::max(worst, RelativeError(m.landmark_landmark.block(3 * static_cast<Eigen::Index>(i2),
                                                                        3 * static_cast<Eigen::Index>(i), 3, 3),
                                              d.cov.block(o2, ol, 3, 3)));
      }
    }
    EXPECT_LT(worst, 1e-3) << ToString(gauge);
    // The diagonal blocks are the marginals.
    EXPECT_LT(RelativeError(m.landmark_landmark.block(0, 0, 3, 3), m.landmarks[1]), 1e-9) << ToString(gauge);
  }
}

// Every gauge mode with every kind of absolute factor: the marginals are the
// dense inverse of the posed information, or its pseudo-inverse where the
// posed problem leaves gauge directions free (the free gauge without absolute
// factors; one surveyed landmark leaves the yaw about it).
class CovarianceWithAbsoluteFactors : public ::testing::TestWithParam<testing::AbsoluteFactorCase> {};

TEST_P(CovarianceWithAbsoluteFactors, MatchesTheDenseInverseOfTheProblemAsPosed) {
  const testing::AbsoluteFactorCase c = GetParam();
  RefineOptions options;
  options.smoother.gauge = c.gauge;
  options.smoother.progress = false;
  options.smoother.landmark_prior = (c.absolute & testing::kLandmarkPriors) != 0;
  options.smoother.biases = c.biases;
  StatusOr<RefineResult> r = Refine(testing::MakeAbsoluteFactorDataset(c.absolute, 5), options);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r.value().covariances.has_value()) << r.value().covariance_error;
  const MarginalCovariances& m = *r.value().covariances;
  SmootherProblem* p = r.value().problem.get();
  const bool posed_singular =
      c.gauge == GaugeMode::kFree &&
      (c.absolute == 0 || c.absolute == testing::kOneKnownLandmark);
  const Dense d = DenseCovariance(p, posed_singular);
  double worst = 0.0;
  for (int k = 0; k < p->num_keyframes(); k += 3) {
    const int o = d.state_offset[static_cast<std::size_t>(k)];
    const auto* manifold = dynamic_cast<const NavStateManifold*>(p->problem().GetManifold(p->state_block(k)));
    const std::vector<int>& free = manifold->free_directions();
    Eigen::MatrixXd reference = Eigen::MatrixXd::Zero(9, 9);
    for (std::size_t i = 0; i < free.size(); ++i) {
      for (std::size_t j = 0; j < free.size(); ++j) {
        reference(free[i], free[j]) = d.cov(o + static_cast<int>(i), o + static_cast<int>(j));
      }
    }
    worst = std::max(worst, RelativeError(m.states[static_cast<std::size_t>(k)], reference));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    const int o = d.landmark_offset[static_cast<std::size_t>(l)];
    if (o < 0) {
      EXPECT_EQ(m.landmarks[static_cast<std::size_t>(l)].norm(), 0.0);
      continue;
    }
    worst = std::max(worst, RelativeError(m.landmarks[static_cast<std::size_t>(l)], d.cov.block(o, o, 3, 3)));
  }
  EXPECT_EQ(d.bias_offset >= 0, c.biases != BiasMode::kNone);
  if (d.bias_offset >= 0) {
    worst = std::max(worst, RelativeError(m.biases[0], d.cov.block(d.bias_offset, d.bias_offset, 6, 6)));
  }
  EXPECT_LT(worst, 1e-3) << c.Name() << "; covariance gauge: " << m.gauge;
}

INSTANTIATE_TEST_SUITE_P(EveryGaugeAndAbsoluteFactor, CovarianceWithAbsoluteFactors,
                         ::testing::ValuesIn(testing::AllAbsoluteFactorCases()), testing::AbsoluteFactorCaseName);
INSTANTIATE_TEST_SUITE_P(TiltedGaugeBlock, CovarianceWithAbsoluteFactors,
                         ::testing::ValuesIn(testing::BiasedAbsoluteFactorCases()), testing::AbsoluteFactorCaseName);

}  // namespace
}  // namespace obslam
