#include "obslam/solver/gauge_transform.h"

#include <vector>

#include <Eigen/Geometry>

#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

namespace {
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

Eigen::Matrix3d GaugeTransform::R() const {
  return Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

NavState GaugeTransform::Apply(const NavState& x) const {
  const Eigen::Matrix3d Rz = R();
  NavState y;
  y.p_n = Rz * x.p_n + t_n;
  y.v_n = Rz * x.v_n;
  y.C_nb = Rz * x.C_nb;
  return y;
}

Eigen::Matrix<double, 9, 4> GaugeTransform::JacobianWrtGauge(const NavState& x) {
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  Eigen::Matrix<double, 9, 4> J = Eigen::Matrix<double, 9, 4>::Zero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 1>(0, 3) = u.cross(x.p_n);
  J.block<3, 1>(3, 3) = u.cross(x.v_n);
  J.block<3, 1>(6, 3) = -u;
  return J;
}

GaugeTransformedCost::GaugeTransformedCost(const ceres::CostFunction* wrapped) : wrapped_(wrapped) {
  set_num_residuals(wrapped_->num_residuals());
  std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
  *sizes = wrapped_->parameter_block_sizes();
  sizes->push_back(4);
}

bool GaugeTransformedCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const std::vector<int32_t>& sizes = wrapped_->parameter_block_sizes();
  const std::size_t n = sizes.size();
  const GaugeTransform G = GaugeTransform::FromBlock(parameters[n]);
  std::vector<NavStateBlock> moved(n);
  std::vector<const double*> p(n);
  for (std::size_t b = 0; b < n; ++b) {
    if (sizes[b] == kNavStateAmbientSize) {
      moved[b] = ToBlock(G.Apply(FromBlock(parameters[b])));
      p[b] = moved[b].data();
    } else {
      p[b] = parameters[b];
    }
  }
  if (jacobians == nullptr) return wrapped_->Evaluate(p.data(), residuals, nullptr);

  const int m = num_residuals();
  std::vector<RowMajorMatrix> J(n);
  std::vector<double*> jac(n);
  for (std::size_t b = 0; b < n; ++b) {
    J[b].resize(m, sizes[b]);
    jac[b] = J[b].data();
  }
  if (!wrapped_->Evaluate(p.data(), residuals, jac.data())) return false;

  Eigen::MatrixXd J_g = Eigen::MatrixXd::Zero(m, 4);
  const Eigen::Matrix3d Rz = G.R();
  Eigen::Matrix<double, 9, 9> R9 = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < 3; ++i) R9.block<3, 3>(3 * i, 3 * i) = Rz;
  for (std::size_t b = 0; b < n; ++b) {
    if (sizes[b] != kNavStateAmbientSize) {
      if (jacobians[b] != nullptr) {
        Eigen::Map<RowMajorMatrix>(jacobians[b], m, sizes[b]) = J[b];
      }
      continue;
    }
    // Tangent Jacobian at the moved state, then chained.
    const Eigen::MatrixXd J_t = J[b] * NavStateManifold::FullPlusJacobian(moved[b].data());
    J_g += J_t * GaugeTransform::JacobianWrtGauge(FromBlock(moved[b].data()));
    if (jacobians[b] != nullptr) {
      Eigen::Map<RowMajorMatrix>(jacobians[b], m, 10) =
          J_t * R9 * NavStateManifold::FullMinusJacobian(parameters[b]);
    }
  }
  if (jacobians[n] != nullptr) Eigen::Map<RowMajorMatrix>(jacobians[n], m, 4) = J_g;
  return true;
}

}  // namespace obslam
