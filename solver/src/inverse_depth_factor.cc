#include "obslam/solver/inverse_depth_factor.h"

#include <cmath>

#include <glog/logging.h>

#include "ceres_block_maps.h"
#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

namespace {

void CheckMeasurement(const Eigen::Vector2d& uv, double sigma) {
  CHECK(uv.allFinite()) << "InverseDepthFactor: the measured pixel must be finite, got (" << uv.transpose() << ")";
  CHECK(std::isfinite(sigma) && sigma > 0.0) << "InverseDepthFactor: pixel_sigma must be positive and finite, got "
                                             << sigma;
}

Eigen::Vector3d Ray(const double* lambda) { return {lambda[0], lambda[1], 1.0}; }

// The whitened residual of the homogeneous camera point q, and d r / d q.
bool Residual(const PinholeCamera& camera, const Eigen::Vector3d& q, const Eigen::Vector2d& uv_measured,
              double inverse_sigma, double* residuals, Eigen::Matrix<double, 2, 3>* d_r_d_q) {
  Eigen::Vector2d uv;
  if (!camera.Project(q, &uv, d_r_d_q)) return false;
  internal::MapResidual<2>(residuals) = inverse_sigma * (uv - uv_measured);
  if (d_r_d_q != nullptr) *d_r_d_q *= inverse_sigma;
  return true;
}

}  // namespace

bool ToInverseDepth(const NavState& x_a, const PinholeCamera& anchor, const Eigen::Vector3d& m_n, double* lambda) {
  const Eigen::Vector3d p_c = anchor.CameraFromBody(x_a.C_nb.transpose() * (m_n - x_a.p_n));
  if (!(p_c.z() > 0.0)) return false;
  lambda[0] = p_c.x() / p_c.z();
  lambda[1] = p_c.y() / p_c.z();
  lambda[2] = 1.0 / p_c.z();
  return true;
}

Eigen::Vector3d FromInverseDepth(const NavState& x_a, const PinholeCamera& anchor, const double* lambda) {
  return x_a.p_n + x_a.C_nb * (anchor.C_bc() * Ray(lambda) / lambda[2] + anchor.r_b());
}

InverseDepthFactor::InverseDepthFactor(const PinholeCamera& anchor, const PinholeCamera& camera,
                                       const Eigen::Vector2d& uv_measured, double pixel_sigma)
    : anchor_(&anchor), camera_(&camera), uv_measured_(uv_measured), inverse_sigma_(1.0 / pixel_sigma) {
  CheckMeasurement(uv_measured, pixel_sigma);
}

bool InverseDepthFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const NavState x_a = FromBlock(parameters[0]);
  const NavState x_k = FromBlock(parameters[1]);
  const double* lambda = parameters[2];
  const double rho = lambda[2];
  const Eigen::Vector3d w = anchor_->C_bc() * Ray(lambda) + rho * anchor_->r_b();
  const Eigen::Vector3d u = x_a.C_nb * w;
  const Eigen::Vector3d z = rho * (x_a.p_n - x_k.p_n) + u;
  const Eigen::Matrix3d C_ck = camera_->C_bc().transpose() * x_k.C_nb.transpose();  // nav -> camera k
  const Eigen::Vector3d q = C_ck * z - rho * camera_->C_bc().transpose() * camera_->r_b();
  Eigen::Matrix<double, 2, 3> d_r_d_q;
  if (!Residual(*camera_, q, uv_measured_, inverse_sigma_, residuals, jacobians != nullptr ? &d_r_d_q : nullptr)) {
    return false;
  }
  if (jacobians == nullptr) return true;
  const Eigen::Matrix<double, 2, 3> d_r_d_z = d_r_d_q * C_ck;
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, 9> d_z_d_a = Eigen::Matrix<double, 3, 9>::Zero();
    d_z_d_a.leftCols<3>() = rho * Eigen::Matrix3d::Identity();
    d_z_d_a.rightCols<3>() = Skew(u);
    internal::MapJacobian<2, 10>(jacobians[0]) = d_r_d_z * d_z_d_a * NavStateManifold::FullMinusJacobian(parameters[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 3, 9> d_z_d_k = Eigen::Matrix<double, 3, 9>::Zero();
    d_z_d_k.leftCols<3>() = -rho * Eigen::Matrix3d::Identity();
    d_z_d_k.rightCols<3>() = -Skew(z);
    internal::MapJacobian<2, 10>(jacobians[1]) = d_r_d_z * d_z_d_k * NavStateManifold::FullMinusJacobian(parameters[1]);
  }
  if (jacobians[2] != nullptr) {
    Eigen::Matrix3d d_q_d_lambda;
    d_q_d_lambda.leftCols<2>() = C_ck * x_a.C_nb * anchor_->C_bc().leftCols<2>();
    d_q_d_lambda.col(2) = C_ck * (x_a.p_n - x_k.p_n + x_a.C_nb * anchor_->r_b()) -
                          camera_->C_bc().transpose() * camera_->r_b();
    internal::MapJacobian<2, 3>(jacobians[2]) = d_r_d_q * d_q_d_lambda;
  }
  return true;
}

InverseDepthSameKeyframeFactor::InverseDepthSameKeyframeFactor(const PinholeCamera& anchor, const PinholeCamera& camera,
                                                               const Eigen::Vector2d& uv_measured, double pixel_sigma)
    : anchor_(&anchor), camera_(&camera), uv_measured_(uv_measured), inverse_sigma_(1.0 / pixel_sigma) {
  CheckMeasurement(uv_measured, pixel_sigma);
}

bool InverseDepthSameKeyframeFactor::Evaluate(double const* const* parameters, double* residuals,
                                              double** jacobians) const {
  const double* lambda = parameters[0];
  const Eigen::Matrix3d C_kc = camera_->C_bc().transpose();  // body -> camera k
  const Eigen::Vector3d baseline_b = anchor_->r_b() - camera_->r_b();
  const Eigen::Vector3d q = C_kc * (anchor_->C_bc() * Ray(lambda) + lambda[2] * baseline_b);
  Eigen::Matrix<double, 2, 3> d_r_d_q;
  if (!Residual(*camera_, q, uv_measured_, inverse_sigma_, residuals, jacobians != nullptr ? &d_r_d_q : nullptr)) {
    return false;
  }
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  Eigen::Matrix3d d_q_d_lambda;
  d_q_d_lambda.leftCols<2>() = C_kc * anchor_->C_bc().leftCols<2>();
  d_q_d_lambda.col(2) = C_kc * baseline_b;
  internal::MapJacobian<2, 3>(jacobians[0]) = d_r_d_q * d_q_d_lambda;
  return true;
}

}  // namespace obslam
