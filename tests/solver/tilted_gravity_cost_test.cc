// The factors that see gravity (gravity_dependent_factor.h) and the tilted
// gauge block acting on them through gravity (tilted_gravity_cost.h): dr/dg_n
// against central differences in gravity; the wrapper the same function, with
// the same Jacobians, as moving every state and landmark by G(g)
// (gauge_transformed_cost.h), at random states and a gauge block away from
// zero; and its Jacobians, the gauge block's included, against central
// differences.

#include "obslam/solver/tilted_gravity_cost.h"

#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "obslam/solver/gauge_transformed_cost.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/propagated_inverse_depth_factor.h"
#include "obslam/solver/propagated_landmark_factor.h"
#include "obslam/solver/propagated_reprojection_factor.h"
#include "cost_function_checker.h"
#include "propagated_frame.h"
#include "test_utils.h"

namespace obslam {
namespace {

using testing::Anchor;
using testing::BiasBlock;
using testing::Frame;
using testing::kGravity;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using R = BlockRole;

// One factor of each kind that sees gravity, at the blocks of a random frame.
struct Case {
  std::string name;
  std::unique_ptr<ceres::CostFunction> factor;
  std::vector<BlockRole> roles;
  std::vector<double*> blocks;
};

// The storage the cases' blocks point into.
struct Blocks {
  NavStateBlock x_k, x_j;
  std::array<double, 6> b;
  Eigen::Vector3d m_n;
  Anchor anchor;
  std::array<double, 3> lambda_k;
  bool anchored_at_k = false;
};

std::vector<Case> Cases(const PinholeCamera& camera, const Frame& f, std::mt19937& rng, Blocks* s) {
  s->x_k = ToBlock(f.x_k);
  s->b = BiasBlock(f.b);
  s->m_n = f.m_n;
  s->anchor = testing::AnchorFor(camera, f.m_n, rng);
  s->anchored_at_k = ToInverseDepth(f.x_k, camera, f.m_n, s->lambda_k.data());
  // x_j off the IMU's prediction, so that every residual is away from zero.
  NavState x_j = f.delta->Predict(f.x_k, f.b, kGravity);
  x_j.p_n += Eigen::Vector3d(0.03, -0.02, 0.05);
  x_j.v_n += Eigen::Vector3d(-0.01, 0.02, 0.01);
  x_j.C_nb = x_j.C_nb * Exp(Eigen::Vector3d(2e-3, -1e-3, 3e-3));
  s->x_j = ToBlock(x_j);

  std::vector<Case> cases;
  cases.push_back({"imu", std::make_unique<ImuFactor>(*f.delta, kGravity), {R::kNavState, R::kNavState, R::kBias},
                   {s->x_k.data(), s->x_j.data(), s->b.data()}});
  const Eigen::Vector3d y_b = f.x_k.C_nb.transpose() * (f.m_n - f.x_k.p_n);
  for (CameraModel model : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
    const Eigen::Vector3d z = PredictMeasurement(model, y_b) + Eigen::Vector3d(0.02, -0.01, 0.015);
    cases.push_back({"landmark " + ToString(model),
                     std::make_unique<PropagatedLandmarkFactor>(model, z, Eigen::Vector3d(0.05, 0.02, 0.03), f.delta,
                                                                kGravity),
                     {R::kNavState, R::kBias, R::kLandmark},
                     {s->x_k.data(), s->b.data(), s->m_n.data()}});
  }
  const Eigen::Vector2d uv = f.uv + Eigen::Vector2d(1.5, -2.0);
  cases.push_back({"pixel, xyz", std::make_unique<PropagatedReprojectionFactor>(camera, uv, 1.1, f.delta, kGravity),
                   {R::kNavState, R::kBias, R::kLandmark},
                   {s->x_k.data(), s->b.data(), s->m_n.data()}});
  const PropagatedPixel pixel{&camera, &camera, uv, 1.1, f.delta, kGravity};
  cases.push_back({"pixel, inverse depth", std::make_unique<PropagatedInverseDepthFactor>(pixel),
                   {R::kNavState, R::kNavState, R::kBias, R::kAnchoredLandmark},
                   {s->anchor.x_a.data(), s->x_k.data(), s->b.data(), s->anchor.lambda.data()}});
  if (s->anchored_at_k) {
    cases.push_back({"pixel, inverse depth at the anchor", std::make_unique<PropagatedInverseDepthAnchorFactor>(pixel),
                     {R::kNavState, R::kBias, R::kAnchoredLandmark},
                     {s->x_k.data(), s->b.data(), s->lambda_k.data()}});
  }
  return cases;
}

// r and every Jacobian of `cost` at `blocks`.
struct Evaluation {
  Eigen::VectorXd r;
  std::vector<RowMajor> J;
};

Evaluation Evaluate(const ceres::CostFunction& cost, const std::vector<double*>& blocks) {
  Evaluation e;
  e.r.resize(cost.num_residuals());
  std::vector<double*> jac;
  for (int32_t size : cost.parameter_block_sizes()) {
    e.J.emplace_back(cost.num_residuals(), size);
    jac.push_back(e.J.back().data());
  }
  std::vector<const double*> p(blocks.begin(), blocks.end());
  EXPECT_TRUE(cost.Evaluate(p.data(), e.r.data(), jac.data()));
  return e;
}

TEST(GravityDependentFactor, GravityJacobianMatchesCentralDifferences) {
  std::mt19937 rng(71);
  const PinholeCamera camera = testing::EurocCam0();
  int checked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Blocks s;
    for (const Case& c : Cases(camera, testing::RandomFrame(camera, rng), rng, &s)) {
      const auto& factor = dynamic_cast<const GravityDependentFactor&>(*c.factor);
      const std::string what = c.name + ", trial " + std::to_string(trial);
      const int m = c.factor->num_residuals();
      std::vector<const double*> p(c.blocks.begin(), c.blocks.end());
      const Evaluation own = Evaluate(*c.factor, c.blocks);
      // Evaluate is EvaluateAtGravity at the factor's own gravity.
      Evaluation at = own;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      at.r.setConstant(nan);
      std::vector<double*> jac;
      for (RowMajor& J : at.J) {
        J.setConstant(nan);
        jac.push_back(J.data());
      }
      RowMajor dr_dg = RowMajor::Constant(m, 3, nan);
      ASSERT_TRUE(factor.EvaluateAtGravity(factor.gravity(), p.data(), at.r.data(), jac.data(), dr_dg.data())) << what;
      EXPECT_EQ(at.r, own.r) << what;
      for (std::size_t b = 0; b < at.J.size(); ++b) EXPECT_EQ(at.J[b], own.J[b]) << what << ", block " << b;

      const double h = 1e-5;
      Eigen::MatrixXd numeric(m, 3);
      for (int i = 0; i < 3; ++i) {
        Eigen::VectorXd plus(m), minus(m);
        const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(i);
        ASSERT_TRUE(factor.EvaluateAtGravity(factor.gravity() + e, p.data(), plus.data(), nullptr, nullptr));
        ASSERT_TRUE(factor.EvaluateAtGravity(factor.gravity() - e, p.data(), minus.data(), nullptr, nullptr));
        numeric.col(i) = (plus - minus) / (2 * h);
      }
      EXPECT_GT(numeric.norm(), 1e-3) << what << ": gravity moves the residual";
      EXPECT_TRUE(testing::MatricesNear(dr_dg, numeric, 1e-6)) << what;
      ++checked;
    }
  }
  EXPECT_GE(checked, 60);  // six cases a trial, and an anchor case where x_k's camera sees m_n
}

// A tilted gauge block away from zero in every coordinate.
constexpr double kGauge[kTiltedGaugeBlockSize] = {12.0, -7.0, 3.0, 0.4, 0.15, -0.2};

TEST(TiltedGravityCost, IsTheFactorAtTheStatesMovedByTheGaugeBlock) {
  std::mt19937 rng(72);
  const PinholeCamera camera = testing::EurocCam0();
  const GaugeBlockSpec spec{kTiltedGaugeBlockSize, Eigen::Vector3d(5.0, -3.0, 100.0)};
  const TiltBiasShift shift{RotationFromRpy({0.2, -0.1, 0.8}), kGravity};
  for (int trial = 0; trial < 10; ++trial) {
    Blocks s;
    for (const Case& c : Cases(camera, testing::RandomFrame(camera, rng), rng, &s)) {
      const std::string what = c.name + ", trial " + std::to_string(trial);
      std::vector<double> g(kGauge, kGauge + kTiltedGaugeBlockSize);
      std::vector<double*> blocks = c.blocks;
      blocks.push_back(g.data());
      const Evaluation through_gravity = Evaluate(TiltedGravityCost(c.factor.get(), c.roles, &shift), blocks);
      const Evaluation moved = Evaluate(GaugeTransformedCost(c.factor.get(), c.roles, spec, &shift), blocks);
      EXPECT_TRUE(testing::MatricesNear(through_gravity.r, moved.r, 1e-9)) << what;
      EXPECT_GT((through_gravity.r - Evaluate(*c.factor, c.blocks).r).norm(), 1e-3) << what << ": the tilt is seen";
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        EXPECT_TRUE(testing::MatricesNear(through_gravity.J[b], moved.J[b], 1e-8)) << what << ", block " << b;
      }
      // Translation and yaw: no column at all.
      EXPECT_EQ(through_gravity.J.back().leftCols<4>().cwiseAbs().maxCoeff(), 0.0) << what;
    }
  }
}

// Ceres passes no Jacobian for a constant block: each left out in turn, the
// others (the gauge block's needs the bias block's) are those of the full
// evaluation.
TEST(TiltedGravityCost, BlocksWithoutAJacobianLeaveTheOthersAlone) {
  std::mt19937 rng(74);
  const PinholeCamera camera = testing::EurocCam0();
  const TiltBiasShift shift{RotationFromRpy({0.1, 0.3, -0.5}), kGravity};
  Blocks s;
  for (const Case& c : Cases(camera, testing::RandomFrame(camera, rng), rng, &s)) {
    std::vector<double> g(kGauge, kGauge + kTiltedGaugeBlockSize);
    std::vector<double*> blocks = c.blocks;
    blocks.push_back(g.data());
    const TiltedGravityCost cost(c.factor.get(), c.roles, &shift);
    const Evaluation full = Evaluate(cost, blocks);
    std::vector<const double*> p(blocks.begin(), blocks.end());
    for (std::size_t left_out = 0; left_out < blocks.size(); ++left_out) {
      Evaluation e = full;
      std::vector<double*> jac;
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        e.J[b].setConstant(std::numeric_limits<double>::quiet_NaN());
        jac.push_back(b == left_out ? nullptr : e.J[b].data());
      }
      ASSERT_TRUE(cost.Evaluate(p.data(), e.r.data(), jac.data())) << c.name;
      EXPECT_EQ(e.r, full.r) << c.name;
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (b != left_out) EXPECT_EQ(e.J[b], full.J[b]) << c.name << ", block " << b << " without " << left_out;
      }
    }
  }
}

TEST(TiltedGravityCost, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(73);
  const PinholeCamera camera = testing::EurocCam0();
  const TiltBiasShift shift{RotationFromRpy({-0.3, 0.2, 2.0}), kGravity};
  for (int trial = 0; trial < 5; ++trial) {
    Blocks s;
    for (const Case& c : Cases(camera, testing::RandomFrame(camera, rng), rng, &s)) {
      std::vector<double> g(kGauge, kGauge + kTiltedGaugeBlockSize);
      std::vector<double*> blocks = c.blocks;
      blocks.push_back(g.data());
      testing::ExpectJacobiansMatchCentralDifferences(TiltedGravityCost(c.factor.get(), c.roles, &shift), blocks, 1e-5,
                                                      c.name + ", trial " + std::to_string(trial));
    }
  }
}

}  // namespace
}  // namespace obslam
