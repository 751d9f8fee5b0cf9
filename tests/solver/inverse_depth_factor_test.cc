// The inverse-depth reprojection factors (inverse_depth_factor.h): Jacobians
// against central differences through the nav-state manifold's Plus, the
// same residual as the xyz factor at the same point, the round trip of the
// coordinates, and a point at infinity (rho = 0) as an ordinary value.

#include "obslam/solver/inverse_depth_factor.h"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/reprojection_factor.h"
#include "cost_function_checker.h"

namespace obslam {
namespace {

PinholeCamera Make(const PinholeIntrinsics& k, DistortionModel model, const std::vector<double>& c,
                   const Eigen::Matrix3d& C_bc, const Eigen::Vector3d& r_b) {
  const StatusOr<LensDistortion> distortion = LensDistortion::Create(model, c);
  EXPECT_TRUE(distortion.ok()) << distortion.status().message();
  const StatusOr<PinholeCamera> camera = PinholeCamera::Create(k, distortion.value(), 752, 480, C_bc, r_b);
  EXPECT_TRUE(camera.ok()) << camera.status().message();
  return camera.value();
}

// A stereo pair looking along the body's x axis, 11 cm apart, with lenses.
PinholeCamera Left() {
  return Make({458.654, 457.296, 367.215, 248.375}, DistortionModel::kRadialTangential,
              {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, RotationFromRpy({-1.55, 0.02, -1.58}),
              {0.05, 0.055, -0.01});
}
PinholeCamera Right() {
  return Make({457.587, 456.134, 379.999, 255.238}, DistortionModel::kEquidistant, {0.01, -0.004, 0.001, 0.0002},
              RotationFromRpy({-1.58, -0.01, -1.56}), {0.05, -0.055, -0.01});
}

NavState RandomState(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  NavState x;
  x.p_n = {10 * g(rng), 10 * g(rng), 2 * g(rng)};
  x.v_n = {g(rng), g(rng), 0.2 * g(rng)};
  x.C_nb = Exp(Eigen::Vector3d(g(rng), g(rng), g(rng)));
  return x;
}

// x moved by a small random motion (a later keyframe).
NavState Moved(const NavState& x, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  NavState y = x;
  y.p_n += 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  y.C_nb = Exp(0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng))) * x.C_nb;
  return y;
}

// A nav-frame point at 1-20 m in view of `anchor` at x_a.
Eigen::Vector3d PointInView(const PinholeCamera& anchor, const NavState& x_a, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 751.0), v(0.0, 479.0), depth(1.0, 20.0);
  Eigen::Vector3d ray_c;
  while (!anchor.Unproject({u(rng), v(rng)}, &ray_c)) {
  }
  const Eigen::Vector3d p_c = depth(rng) * ray_c / ray_c.z();
  return x_a.p_n + x_a.C_nb * (anchor.C_bc() * p_c + anchor.r_b());
}

// The pixel of m_n by camera at x, if it projects.
bool PixelOf(const PinholeCamera& camera, const NavState& x, const Eigen::Vector3d& m_n, Eigen::Vector2d* uv) {
  return camera.Project(camera.CameraFromBody(x.C_nb.transpose() * (m_n - x.p_n)), uv);
}

TEST(InverseDepthFactor, CoordinatesRoundTrip) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const NavState x_a = RandomState(rng);
    const Eigen::Vector3d m = PointInView(Left(), x_a, rng);
    double lambda[3];
    ASSERT_TRUE(ToInverseDepth(x_a, Left(), m, lambda));
    EXPECT_GT(lambda[2], 0.0);
    EXPECT_LT((FromInverseDepth(x_a, Left(), lambda) - m).norm(), 1e-9 * (1.0 + m.norm()));
  }
  // Behind the anchor camera: no inverse depth.
  const NavState x_a = RandomState(rng);
  const Eigen::Vector3d in_front = PointInView(Left(), x_a, rng);
  const Eigen::Vector3d c_n = x_a.p_n + x_a.C_nb * Left().r_b();
  double lambda[3];
  EXPECT_FALSE(ToInverseDepth(x_a, Left(), c_n - (in_front - c_n), lambda));
}

TEST(InverseDepthFactor, JacobiansMatchCentralDifferencesAndTheXyzResidual) {
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 200 && checked < 40; ++trial) {
    const bool stereo = trial % 2 == 1;
    const PinholeCamera anchor = Left();
    const PinholeCamera camera = stereo ? Right() : Left();
    const NavState x_a = RandomState(rng);
    const NavState x_k = Moved(x_a, rng);
    const Eigen::Vector3d m = PointInView(anchor, x_a, rng);
    Eigen::Vector2d uv;
    if (!PixelOf(camera, x_k, m, &uv)) continue;
    const Eigen::Vector2d measured = uv + Eigen::Vector2d(0.8, -1.1);
    double lambda[3];
    ASSERT_TRUE(ToInverseDepth(x_a, anchor, m, lambda));
    NavStateBlock a = ToBlock(x_a), k = ToBlock(x_k);
    const InverseDepthFactor factor(anchor, camera, measured, 1.5);
    const std::string what = std::string(stereo ? "right" : "left") + " camera, trial " + std::to_string(trial);
    testing::ExpectJacobiansMatchCentralDifferences(factor, {a.data(), k.data(), lambda}, 1e-6, what);
    // The same residual as the xyz factor at the same point.
    const ReprojectionFactor xyz(camera, measured, 1.5);
    Eigen::Vector2d r_inverse, r_xyz;
    const double* inverse_blocks[] = {a.data(), k.data(), lambda};
    const double* xyz_blocks[] = {k.data(), m.data()};
    ASSERT_TRUE(factor.Evaluate(inverse_blocks, r_inverse.data(), nullptr));
    ASSERT_TRUE(xyz.Evaluate(xyz_blocks, r_xyz.data(), nullptr));
    EXPECT_LT((r_inverse - r_xyz).norm(), 1e-8) << what;
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

TEST(InverseDepthFactor, SameKeyframeFactorIsTheXyzResidualAtTheAnchor) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const PinholeCamera anchor = Left();
    const PinholeCamera camera = trial % 2 == 0 ? Left() : Right();
    const NavState x_a = RandomState(rng);
    const Eigen::Vector3d m = PointInView(anchor, x_a, rng);
    Eigen::Vector2d uv;
    if (!PixelOf(camera, x_a, m, &uv)) continue;
    double lambda[3];
    ASSERT_TRUE(ToInverseDepth(x_a, anchor, m, lambda));
    const Eigen::Vector2d measured = uv + Eigen::Vector2d(-0.4, 0.9);
    const InverseDepthSameKeyframeFactor factor(anchor, camera, measured, 0.7);
    testing::ExpectJacobiansMatchCentralDifferences(factor, {lambda}, 1e-6, "trial " + std::to_string(trial));
    NavStateBlock a = ToBlock(x_a);
    const ReprojectionFactor xyz(camera, measured, 0.7);
    Eigen::Vector2d r_inverse, r_xyz;
    const double* inverse_blocks[] = {lambda};
    const double* xyz_blocks[] = {a.data(), m.data()};
    ASSERT_TRUE(factor.Evaluate(inverse_blocks, r_inverse.data(), nullptr));
    ASSERT_TRUE(xyz.Evaluate(xyz_blocks, r_xyz.data(), nullptr));
    EXPECT_LT((r_inverse - r_xyz).norm(), 1e-8);
  }
}

// rho = 0, a point at infinity along the anchor's ray, is the limit of ever
// farther points: finite residual and Jacobians.
TEST(InverseDepthFactor, PointAtInfinityIsTheLimitOfFarPoints) {
  std::mt19937 rng(8);
  const NavState x_a = RandomState(rng);
  const NavState x_k = Moved(x_a, rng);
  double lambda[3] = {0.05, -0.08, 0.0};
  const PinholeCamera camera = Left();
  const InverseDepthFactor factor(camera, camera, {370.0, 250.0}, 1.0);
  NavStateBlock a = ToBlock(x_a), k = ToBlock(x_k);
  const double* blocks[] = {a.data(), k.data(), lambda};
  Eigen::Vector2d at_infinity;
  ASSERT_TRUE(factor.Evaluate(blocks, at_infinity.data(), nullptr));
  ASSERT_TRUE(at_infinity.allFinite());
  double far[3] = {lambda[0], lambda[1], 1e-9};
  const Eigen::Vector3d m_far = FromInverseDepth(x_a, camera, far);
  const ReprojectionFactor xyz(camera, {370.0, 250.0}, 1.0);
  Eigen::Vector2d r_far;
  const double* xyz_blocks[] = {k.data(), m_far.data()};
  ASSERT_TRUE(xyz.Evaluate(xyz_blocks, r_far.data(), nullptr));
  EXPECT_LT((at_infinity - r_far).norm(), 1e-5);
  testing::ExpectJacobiansMatchCentralDifferences(factor, {a.data(), k.data(), lambda}, 1e-6, "rho = 0");
}

}  // namespace
}  // namespace obslam
