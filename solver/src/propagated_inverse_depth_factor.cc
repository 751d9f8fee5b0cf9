#include "obslam/solver/propagated_inverse_depth_factor.h"

#include <cmath>
#include <utility>

#include <glog/logging.h>

#include "ceres_block_maps.h"
#include "obslam/core/so3.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"
#include "propagated_pose.h"

namespace obslam {

namespace {

void Check(const PropagatedPixel& p) {
  CHECK(p.anchor != nullptr && p.camera != nullptr && p.delta != nullptr) << "PropagatedInverseDepthFactor: null input";
  CHECK(p.uv_measured.allFinite()) << "PropagatedInverseDepthFactor: the measured pixel must be finite";
  CHECK(std::isfinite(p.pixel_sigma) && p.pixel_sigma > 0.0)
      << "PropagatedInverseDepthFactor: pixel_sigma must be positive and finite, got " << p.pixel_sigma;
}

// The residual at gravity g_n and, when d is set, the tangent Jacobians with
// respect to x_a, x_k (as the observer), b_k and lambda, and dr/dg_n.
struct Derivatives {
  Eigen::Matrix<double, 2, 9> x_a, x_k;
  Eigen::Matrix<double, 2, 6> b;
  Eigen::Matrix<double, 2, 3> lambda;
  Eigen::Matrix<double, 2, 3> g_n;
};

bool EvaluateAt(const PropagatedPixel& px, const Eigen::Vector3d& g_n, const double* x_a_block,
                const double* x_k_block, const double* b_block, const double* lambda, double* residuals,
                Derivatives* d) {
  const NavState x_a = FromBlock(x_a_block);
  const NavState x_k = FromBlock(x_k_block);
  const internal::PropagatedPose pose = internal::Propagate(x_k, BiasesFromBlock(b_block), *px.delta, g_n);
  const double rho = lambda[2];
  const Eigen::Vector3d w = px.anchor->C_bc() * Eigen::Vector3d(lambda[0], lambda[1], 1.0) + rho * px.anchor->r_b();
  const Eigen::Vector3d u = x_a.C_nb * w;
  const Eigen::Vector3d z = rho * (x_a.p_n - pose.p_t) + u;
  const Eigen::Matrix3d C_ct = px.camera->C_bc().transpose() * pose.C_t.transpose();  // nav -> camera at t
  const Eigen::Vector3d q = C_ct * z - rho * px.camera->C_bc().transpose() * px.camera->r_b();
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> d_uv_d_q;
  if (!px.camera->Project(q, &uv, d != nullptr ? &d_uv_d_q : nullptr)) return false;
  const double inverse_sigma = 1.0 / px.pixel_sigma;
  internal::MapResidual<2>(residuals) = inverse_sigma * (uv - px.uv_measured);
  if (d == nullptr) return true;
  const Eigen::Matrix<double, 2, 3> d_r_d_q = inverse_sigma * d_uv_d_q;
  const Eigen::Matrix<double, 2, 3> A = d_r_d_q * C_ct;
  const Eigen::Matrix<double, 2, 3> J_p = -rho * A;
  const Eigen::Matrix<double, 2, 3> J_psi = -A * Skew(z);
  d->x_k = internal::ChainToKeyframe<2>(J_p, J_psi, pose);
  d->b = internal::ChainToBias<2>(J_p, J_psi, pose, *px.delta, x_k.C_nb);
  d->g_n = internal::GravityJacobian<2>(J_p, pose);
  d->x_a.setZero();
  d->x_a.leftCols<3>() = rho * A;
  d->x_a.rightCols<3>() = A * Skew(u);
  d->lambda.leftCols<2>() = A * x_a.C_nb * px.anchor->C_bc().leftCols<2>();
  d->lambda.col(2) = A * (x_a.p_n - pose.p_t + x_a.C_nb * px.anchor->r_b()) -
                     d_r_d_q * px.camera->C_bc().transpose() * px.camera->r_b();
  return true;
}

}  // namespace

PropagatedInverseDepthFactor::PropagatedInverseDepthFactor(PropagatedPixel pixel) : pixel_(std::move(pixel)) {
  Check(pixel_);
}

bool PropagatedInverseDepthFactor::Evaluate(double const* const* parameters, double* residuals,
                                            double** jacobians) const {
  return EvaluateAtGravity(pixel_.g_n, parameters, residuals, jacobians, nullptr);
}

bool PropagatedInverseDepthFactor::EvaluateAtGravity(const Eigen::Vector3d& g_n, double const* const* parameters,
                                                     double* residuals, double** jacobians, double* dr_dg) const {
  Derivatives d;
  if (!EvaluateAt(pixel_, g_n, parameters[0], parameters[1], parameters[2], parameters[3], residuals,
                  jacobians != nullptr ? &d : nullptr)) {
    return false;
  }
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    internal::MapJacobian<2, 10>(jacobians[0]) = d.x_a * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) {
    internal::MapJacobian<2, 10>(jacobians[1]) = d.x_k * NavStateManifold::FullMinusJacobian(parameters[1]);
  }
  if (jacobians[2] != nullptr) internal::MapJacobian<2, 6>(jacobians[2]) = d.b;
  if (jacobians[3] != nullptr) internal::MapJacobian<2, 3>(jacobians[3]) = d.lambda;
  if (dr_dg != nullptr) internal::MapJacobian<2, 3>(dr_dg) = d.g_n;
  return true;
}

PropagatedInverseDepthAnchorFactor::PropagatedInverseDepthAnchorFactor(PropagatedPixel pixel)
    : pixel_(std::move(pixel)) {
  Check(pixel_);
}

bool PropagatedInverseDepthAnchorFactor::Evaluate(double const* const* parameters, double* residuals,
                                                  double** jacobians) const {
  return EvaluateAtGravity(pixel_.g_n, parameters, residuals, jacobians, nullptr);
}

bool PropagatedInverseDepthAnchorFactor::EvaluateAtGravity(const Eigen::Vector3d& g_n,
                                                           double const* const* parameters, double* residuals,
                                                           double** jacobians, double* dr_dg) const {
  Derivatives d;
  if (!EvaluateAt(pixel_, g_n, parameters[0], parameters[0], parameters[1], parameters[2], residuals,
                  jacobians != nullptr ? &d : nullptr)) {
    return false;
  }
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    internal::MapJacobian<2, 10>(jacobians[0]) = (d.x_a + d.x_k) * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) internal::MapJacobian<2, 6>(jacobians[1]) = d.b;
  if (jacobians[2] != nullptr) internal::MapJacobian<2, 3>(jacobians[2]) = d.lambda;
  if (dr_dg != nullptr) internal::MapJacobian<2, 3>(dr_dg) = d.g_n;
  return true;
}

}  // namespace obslam
