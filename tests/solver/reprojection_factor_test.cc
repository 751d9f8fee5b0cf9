// The reprojection factor: Jacobians against central differences through the
// nav-state manifold's Plus (cost_function_checker.h), its zero at the truth,
// the directions its Jacobian cannot see, and the points it refuses.

#include "obslam/solver/reprojection_factor.h"

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"
#include "cost_function_checker.h"
#include "test_utils.h"

namespace obslam {
namespace {

struct NamedCamera {
  std::string name;
  PinholeCamera camera;
};

PinholeCamera Make(const PinholeIntrinsics& k, DistortionModel model, const std::vector<double>& c, int width,
                   int height, const Eigen::Matrix3d& C_bc, const Eigen::Vector3d& r_b) {
  const StatusOr<LensDistortion> distortion = LensDistortion::Create(model, c);
  EXPECT_TRUE(distortion.ok()) << distortion.status().message();
  const StatusOr<PinholeCamera> camera = PinholeCamera::Create(k, distortion.value(), width, height, C_bc, r_b);
  EXPECT_TRUE(camera.ok()) << camera.status().message();
  return camera.value();
}

// EuRoC cam0 as its sensor.yaml gives it (T_BS included), and TUM-VI cam0's
// equidistant lens on a camera tilted down and to the right, 12 cm forward.
std::vector<NamedCamera> Cameras() {
  Eigen::Matrix3d C_bc_euroc;
  C_bc_euroc << 0.0148655429818, -0.999880929698, 0.00414029679422,  //
      0.999557249008, 0.0149672133247, 0.025715529948,               //
      -0.0257744366974, 0.00375618835797, 0.999660727178;
  return {
      {"euroc_cam0_radtan",
       Make({458.654, 457.296, 367.215, 248.375}, DistortionModel::kRadialTangential,
            {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752, 480, C_bc_euroc,
            {-0.0216401454975, -0.064676986768, 0.00981073058949})},
      {"tumvi_cam0_equidistant",
       Make({190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504},
            DistortionModel::kEquidistant,
            {0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182}, 512,
            512, RotationFromRpy({-1.9, 0.1, -1.4}), {0.12, -0.03, 0.05})},
  };
}

NavState RandomState(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  NavState x;
  x.p_n = {20 * g(rng), 20 * g(rng), 5 * g(rng)};
  x.v_n = {2 * g(rng), 2 * g(rng), 0.5 * g(rng)};
  x.C_nb = Exp(Eigen::Vector3d(g(rng), g(rng), g(rng)));
  return x;
}

// A camera-frame point seen in the image at a random pixel and distance [m].
Eigen::Vector3d RandomVisiblePoint(const PinholeCamera& camera, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, camera.width() - 0.5);
  std::uniform_real_distribution<double> v(-0.5, camera.height() - 0.5);
  std::uniform_real_distribution<double> distance(0.5, 30.0);
  Eigen::Vector3d ray_c;
  while (!camera.Unproject({u(rng), v(rng)}, &ray_c)) {
  }
  return distance(rng) * ray_c;
}

// m_n = p_n + C_nb (C_bc p_c + r_b), the inverse of the factor's chain.
Eigen::Vector3d LandmarkAt(const PinholeCamera& camera, const NavState& x, const Eigen::Vector3d& p_c) {
  return x.p_n + x.C_nb * (camera.C_bc() * p_c + camera.r_b());
}

TEST(ReprojectionFactor, JacobiansMatchCentralDifferencesOnTheManifold) {
  std::mt19937 rng(21);
  for (const NamedCamera& c : Cameras()) {
    for (int trial = 0; trial < 20; ++trial) {
      const NavState x = RandomState(rng);
      const Eigen::Vector3d p_c = RandomVisiblePoint(c.camera, rng);
      Eigen::Vector3d m_n = LandmarkAt(c.camera, x, p_c);
      Eigen::Vector2d uv;
      ASSERT_TRUE(c.camera.Project(p_c, &uv));
      const ReprojectionFactor factor(c.camera, uv + Eigen::Vector2d(1.3, -0.7), 1.5);
      NavStateBlock block = ToBlock(x);
      testing::ExpectJacobiansMatchCentralDifferences(factor, {block.data(), m_n.data()}, 1e-6,
                                                      c.name + " trial " + std::to_string(trial));
    }
  }
}

TEST(ReprojectionFactor, ResidualVanishesAtTheTrueState) {
  std::mt19937 rng(22);
  for (const NamedCamera& c : Cameras()) {
    for (int trial = 0; trial < 20; ++trial) {
      const NavState x = RandomState(rng);
      const Eigen::Vector3d p_c = RandomVisiblePoint(c.camera, rng);
      const Eigen::Vector3d m_n = LandmarkAt(c.camera, x, p_c);
      Eigen::Vector2d uv;
      ASSERT_TRUE(c.camera.Project(p_c, &uv));
      const NavStateBlock block = ToBlock(x);
      const double* parameters[2] = {block.data(), m_n.data()};
      Eigen::Vector2d r;
      ASSERT_TRUE(ReprojectionFactor(c.camera, uv, 0.8).Evaluate(parameters, r.data(), nullptr));
      EXPECT_LT(r.norm(), 1e-9) << c.name << " trial " << trial;
      // A measurement 2 px off in u whitens to 2 / sigma.
      ASSERT_TRUE(ReprojectionFactor(c.camera, uv + Eigen::Vector2d(2.0, 0.0), 0.8)
                      .Evaluate(parameters, r.data(), nullptr));
      EXPECT_TRUE(testing::MatricesNear(r, Eigen::Vector2d(-2.5, 0.0), 1e-9)) << c.name;
    }
  }
}

// Moving the whole world (translation t, or a rotation by theta about any
// axis a: p -> p + a x p, v -> v + a x v, C -> Exp(a) C, i.e. psi = -a,
// m -> m + a x m) leaves the image unchanged, and so does sliding the
// landmark along its ray from the camera centre o_n = p_n + C_nb r_b.
TEST(ReprojectionFactor, JacobianAnnihilatesWorldMotionsAndTheRayDirection) {
  std::mt19937 rng(23);
  for (const NamedCamera& c : Cameras()) {
    for (int trial = 0; trial < 10; ++trial) {
      const NavState x = RandomState(rng);
      const Eigen::Vector3d m_n = LandmarkAt(c.camera, x, RandomVisiblePoint(c.camera, rng));
      Eigen::Vector2d uv;
      ASSERT_TRUE(c.camera.Project(c.camera.CameraFromBody(x.C_nb.transpose() * (m_n - x.p_n)), &uv));
      const ReprojectionFactor factor(c.camera, uv, 1.0);
      NavStateBlock block = ToBlock(x);
      const double* parameters[2] = {block.data(), m_n.data()};
      Eigen::Vector2d r;
      Eigen::Matrix<double, 2, 10, Eigen::RowMajor> d_r_d_x;
      Eigen::Matrix<double, 2, 3, Eigen::RowMajor> d_r_d_m;
      double* jacobians[2] = {d_r_d_x.data(), d_r_d_m.data()};
      ASSERT_TRUE(factor.Evaluate(parameters, r.data(), jacobians));
      const Eigen::Matrix<double, 2, 9> d_r_d_dx = d_r_d_x * NavStateManifold::FullPlusJacobian(block.data());
      const double scale = d_r_d_dx.cwiseAbs().maxCoeff();
      const std::string what = c.name + " trial " + std::to_string(trial);
      EXPECT_LT(d_r_d_dx.middleCols<3>(kVel).cwiseAbs().maxCoeff(), 1e-15 * scale) << what;
      for (int axis = 0; axis < 3; ++axis) {
        const Eigen::Vector3d a = Eigen::Vector3d::Unit(axis);
        Eigen::Matrix<double, 9, 1> world_translation, world_rotation;
        world_translation << a, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero();
        world_rotation << a.cross(x.p_n), a.cross(x.v_n), -a;
        EXPECT_LT((d_r_d_dx * world_translation + d_r_d_m * a).norm(), 1e-12 * scale) << what;
        EXPECT_LT((d_r_d_dx * world_rotation + d_r_d_m * a.cross(m_n)).norm(), 1e-12 * scale * m_n.norm())
            << what;
      }
      const Eigen::Vector3d ray_n = (m_n - (x.p_n + x.C_nb * c.camera.r_b())).normalized();
      EXPECT_LT((d_r_d_m * ray_n).norm(), 1e-12 * scale) << what;
      // ... and only those: the landmark Jacobian has rank 2.
      const Eigen::Matrix<double, 2, 3> landmark_block = d_r_d_m;
      EXPECT_GT(landmark_block.jacobiSvd().singularValues()(1), 1e-3 * scale) << what;
    }
  }
}

TEST(ReprojectionFactor, PointsBehindTheCameraOrBeyondTheLensDomainFailEvaluation) {
  std::mt19937 rng(24);
  // A barrel lens that folds beyond x / z = 0.9 (pinhole_camera_test.cc),
  // mounted with the EuRoC extrinsic.
  const PinholeCamera euroc = Cameras()[0].camera;
  const PinholeCamera folding = Make({400.0, 400.0, 320.0, 240.0}, DistortionModel::kRadialTangential,
                                     {-0.5, 0.0, 0.0, 0.0}, 640, 480, euroc.C_bc(), euroc.r_b());
  const NavState x = RandomState(rng);
  NavStateBlock block = ToBlock(x);
  const ReprojectionFactor factor(folding, {320.0, 240.0}, 1.0);
  Eigen::Vector2d r;
  Eigen::Matrix<double, 2, 10, Eigen::RowMajor> d_r_d_x;
  Eigen::Matrix<double, 2, 3, Eigen::RowMajor> d_r_d_m;
  double* jacobians[2] = {d_r_d_x.data(), d_r_d_m.data()};
  struct Case {
    Eigen::Vector3d p_c;
    bool valid;
  };
  const std::vector<Case> cases = {
      {{0.1, 0.2, 3.0}, true},    // in front
      {{0.8, 0.0, 1.0}, true},    // inside the fold
      {{0.1, 0.2, -3.0}, false},  // behind
      {{0.1, 0.2, 0.0}, false},   // on the image plane
      {{0.9, 0.0, 1.0}, false},   // beyond the fold
  };
  for (const Case& c : cases) {
    Eigen::Vector3d m_n = LandmarkAt(folding, x, c.p_c);
    const double* parameters[2] = {block.data(), m_n.data()};
    EXPECT_EQ(factor.Evaluate(parameters, r.data(), nullptr), c.valid) << c.p_c.transpose();
    EXPECT_EQ(factor.Evaluate(parameters, r.data(), jacobians), c.valid) << c.p_c.transpose();
  }
}

}  // namespace
}  // namespace obslam
