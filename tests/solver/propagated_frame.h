#ifndef OBSLAM_TESTS_SOLVER_PROPAGATED_FRAME_H_
#define OBSLAM_TESTS_SOLVER_PROPAGATED_FRAME_H_

// Random camera frames between keyframes for the tests of the propagated
// factors (propagated_reprojection_factor_test.cc,
// propagated_landmark_factor_test.cc, tilted_gravity_cost_test.cc): a
// keyframe state and bias, the IMU preintegrated from it to the frame, a
// landmark the frame sees and an anchor keyframe for it in inverse depth; and
// the gauge directions such a factor's Jacobian must not see.

#include <array>
#include <memory>
#include <random>
#include <string>

#include <ceres/cost_function.h>
#include <gtest/gtest.h>
#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/pinhole_camera.h"
#include "obslam/core/so3.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/imu_preintegration.h"
#include "obslam/solver/inverse_depth_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam::testing {

inline PinholeCamera EurocCam0() {
  Eigen::Matrix3d C_bc;
  C_bc << 0.0148655429818, -0.999880929698, 0.00414029679422,  //
      0.999557249008, 0.0149672133247, 0.025715529948,         //
      -0.0257744366974, 0.00375618835797, 0.999660727178;
  const StatusOr<LensDistortion> distortion = LensDistortion::Create(
      DistortionModel::kRadialTangential, {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05});
  EXPECT_TRUE(distortion.ok());
  const StatusOr<PinholeCamera> camera = PinholeCamera::Create({458.654, 457.296, 367.215, 248.375},
                                                               distortion.value(), 752, 480, C_bc,
                                                               {-0.0216401454975, -0.064676986768, 0.00981073058949});
  EXPECT_TRUE(camera.ok());
  return camera.value();
}

// A flight's key pieces: keyframe state, bias, the preintegration from it to
// the frame (random 200 Hz readings over 0.05-0.3 s, linearised at a bias
// other than b), and a landmark the frame sees.
struct Frame {
  NavState x_k;
  ImuBiases b;
  std::shared_ptr<const ImuPreintegration> delta;
  Eigen::Vector3d m_n;
  Eigen::Vector2d uv;  // where the frame sees m_n
};

inline const Eigen::Vector3d kGravity = GravityNav(9.81);

inline Frame RandomFrame(const PinholeCamera& camera, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> duration(0.05, 0.3);
  Frame f;
  f.x_k.p_n = {10 * g(rng), 10 * g(rng), 3 * g(rng)};
  f.x_k.v_n = {g(rng), g(rng), 0.3 * g(rng)};
  f.x_k.C_nb = Exp(Eigen::Vector3d(g(rng), g(rng), g(rng)));
  f.b.accel = 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  f.b.gyro = 0.02 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  ImuBiases linearization;
  linearization.accel = f.b.accel + 0.05 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  linearization.gyro = f.b.gyro + 0.01 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  auto pre = std::make_shared<ImuPreintegration>(linearization, ImuNoise{0.02, 0.002});
  const Eigen::Vector3d w = 0.5 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  const Eigen::Vector3d f_b = f.x_k.C_nb.transpose() * -kGravity + Eigen::Vector3d(g(rng), g(rng), g(rng));
  const int samples = static_cast<int>(duration(rng) * 200.0);
  for (int i = 0; i < samples; ++i) {
    pre->Integrate(w + 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng)), f_b + 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng)),
                   0.005);
  }
  f.delta = pre;
  const NavState x_t = pre->Predict(f.x_k, f.b, kGravity);
  std::uniform_real_distribution<double> u(50.0, camera.width() - 50.0);
  std::uniform_real_distribution<double> v(50.0, camera.height() - 50.0);
  std::uniform_real_distribution<double> depth(1.0, 20.0);
  Eigen::Vector3d ray_c;
  while (!camera.Unproject({u(rng), v(rng)}, &ray_c)) {
  }
  f.m_n = x_t.p_n + x_t.C_nb * (camera.C_bc() * (depth(rng) * ray_c) + camera.r_b());
  EXPECT_TRUE(camera.Project(camera.CameraFromBody(x_t.C_nb.transpose() * (f.m_n - x_t.p_n)), &f.uv));
  return f;
}

// An anchor keyframe elsewhere on the flight whose camera sees m_n, 2-25 m
// away, and m_n in inverse depth there.
struct Anchor {
  NavStateBlock x_a;
  std::array<double, 3> lambda;
};

inline Anchor AnchorFor(const PinholeCamera& camera, const Eigen::Vector3d& m_n, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(50.0, camera.width() - 50.0);
  std::uniform_real_distribution<double> v(50.0, camera.height() - 50.0);
  std::uniform_real_distribution<double> depth(2.0, 25.0);
  NavState x;
  x.C_nb = Exp(Eigen::Vector3d(g(rng), g(rng), g(rng)));
  x.v_n = {g(rng), g(rng), 0.2 * g(rng)};
  Eigen::Vector3d ray_c;
  while (!camera.Unproject({u(rng), v(rng)}, &ray_c)) {
  }
  x.p_n = m_n - x.C_nb * (camera.C_bc() * (depth(rng) * ray_c) + camera.r_b());
  Anchor a{ToBlock(x), {}};
  EXPECT_TRUE(ToInverseDepth(x, camera, m_n, a.lambda.data()));
  return a;
}

inline std::array<double, 6> BiasBlock(const ImuBiases& b) { return {b.accel.x(), b.accel.y(), b.accel.z(), b.gyro.x(), b.gyro.y(), b.gyro.z()}; }

// A world translation t (p -> p + t, m -> m + t) and a yaw a = e_z
// (p -> p + a x p, v -> v + a x v, psi = -a, m -> m + a x m) leave a factor on
// (x_k, b_k, m) of the frame f with M residuals unchanged, gravity included;
// a tilt about a horizontal axis, which turns g_n T^2 / 2 against the world,
// does not.
template <int M>
void ExpectSeesTiltButNotTranslationOrYaw(const ceres::CostFunction& factor, const Frame& f, const std::string& what) {
  NavStateBlock x = ToBlock(f.x_k);
  std::array<double, 6> b = BiasBlock(f.b);
  const double* parameters[3] = {x.data(), b.data(), f.m_n.data()};
  Eigen::Matrix<double, M, 1> r;
  Eigen::Matrix<double, M, 10, Eigen::RowMajor> d_r_d_x;
  Eigen::Matrix<double, M, 6, Eigen::RowMajor> d_r_d_b;
  Eigen::Matrix<double, M, 3, Eigen::RowMajor> d_r_d_m;
  double* jacobians[3] = {d_r_d_x.data(), d_r_d_b.data(), d_r_d_m.data()};
  ASSERT_TRUE(factor.Evaluate(parameters, r.data(), jacobians)) << what;
  const Eigen::Matrix<double, M, 9> d_r_d_dx = d_r_d_x * NavStateManifold::FullPlusJacobian(x.data());
  const double scale = d_r_d_dx.cwiseAbs().maxCoeff();
  const auto world_rotation = [&](const Eigen::Vector3d& a) {
    Eigen::Matrix<double, 9, 1> dx;
    dx << a.cross(f.x_k.p_n), a.cross(f.x_k.v_n), -a;
    return Eigen::Matrix<double, M, 1>(d_r_d_dx * dx + d_r_d_m * a.cross(f.m_n));
  };
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d t = Eigen::Vector3d::Unit(axis);
    Eigen::Matrix<double, 9, 1> dx;
    dx << t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero();
    EXPECT_LT((d_r_d_dx * dx + d_r_d_m * t).norm(), 1e-12 * scale) << what;
  }
  const double lever = f.m_n.norm() + f.x_k.p_n.norm() + f.x_k.v_n.norm();
  EXPECT_LT(world_rotation(Eigen::Vector3d::UnitZ()).norm(), 1e-12 * scale * lever) << what;
  const double T = f.delta->duration();
  EXPECT_GT(world_rotation(Eigen::Vector3d::UnitX()).norm(), 1e-3 * scale * T * T) << what;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_SOLVER_PROPAGATED_FRAME_H_
