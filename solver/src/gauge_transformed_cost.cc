#include "obslam/solver/gauge_transformed_cost.h"

#include <glog/logging.h>

#include "obslam/solver/gauge_block.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

namespace {
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

GaugeTransformedCost::GaugeTransformedCost(const ceres::CostFunction* wrapped, const std::vector<BlockRole>& roles,
                                           const GaugeBlockSpec& gauge, const TiltBiasShift* bias_shift)
    : wrapped_(wrapped), roles_(roles), gauge_(gauge), bias_shift_(bias_shift) {
  CHECK_EQ(roles_.size(), wrapped_->parameter_block_sizes().size());
  CHECK(bias_shift_ == nullptr || gauge_.size == kTiltedGaugeBlockSize);
  set_num_residuals(wrapped_->num_residuals());
  std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
  *sizes = wrapped_->parameter_block_sizes();
  sizes->push_back(gauge_.size);
}

bool GaugeTransformedCost::Shifted(BlockRole role) const {
  return role == BlockRole::kBias && bias_shift_ != nullptr;
}

bool GaugeTransformedCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const std::vector<int32_t>& sizes = wrapped_->parameter_block_sizes();
  const std::size_t n = sizes.size();
  const double* g = parameters[n];
  const WorldMotion G = GaugeBlockMotion(g, gauge_);
  std::vector<std::vector<double>> moved(n);
  std::vector<const double*> at(n);
  for (std::size_t b = 0; b < n; ++b) {
    at[b] = parameters[b];
    if (Shifted(roles_[b])) {
      moved[b].assign(parameters[b], parameters[b] + sizes[b]);
      Eigen::Map<Eigen::Vector3d>(moved[b].data()) += bias_shift_->Shift(g);
    } else if (!MovedByGauge(roles_[b])) {
      continue;
    } else if (roles_[b] == BlockRole::kNavState) {
      const NavStateBlock x = ToBlock(G.Apply(FromBlock(parameters[b])));
      moved[b].assign(x.begin(), x.end());
    } else {
      const Eigen::Vector3d m = G.Apply(Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(parameters[b])));
      moved[b].assign(m.data(), m.data() + 3);
    }
    at[b] = moved[b].data();
  }
  if (jacobians == nullptr) return wrapped_->Evaluate(at.data(), residuals, nullptr);

  const int m = num_residuals();
  std::vector<RowMajorMatrix> J(n);
  std::vector<double*> jac(n);
  for (std::size_t b = 0; b < n; ++b) {
    J[b].resize(m, sizes[b]);
    jac[b] = J[b].data();
  }
  if (!wrapped_->Evaluate(at.data(), residuals, jac.data())) return false;

  Eigen::MatrixXd J_g = Eigen::MatrixXd::Zero(m, gauge_.size);
  const Eigen::Matrix3d& R = G.R;
  for (std::size_t b = 0; b < n; ++b) {
    if (Shifted(roles_[b])) J_g += J[b].leftCols<3>() * bias_shift_->Jacobian(g);  // b_a's columns first
    if (!MovedByGauge(roles_[b])) {
      if (jacobians[b] != nullptr) Eigen::Map<RowMajorMatrix>(jacobians[b], m, sizes[b]) = J[b];
      continue;
    }
    if (roles_[b] == BlockRole::kNavState) {
      // Tangent Jacobian at the moved state, then chained.
      const Eigen::MatrixXd J_t = J[b] * NavStateManifold::FullPlusJacobian(at[b]);
      J_g += J_t * GaugeBlockJacobian(FromBlock(at[b]), g, gauge_);
      if (jacobians[b] != nullptr) {
        Eigen::Matrix<double, 9, 9> R9 = Eigen::Matrix<double, 9, 9>::Zero();
        for (int i = 0; i < 3; ++i) R9.block<3, 3>(3 * i, 3 * i) = R;
        Eigen::Map<RowMajorMatrix>(jacobians[b], m, kNavStateAmbientSize) =
            J_t * R9 * NavStateManifold::FullMinusJacobian(parameters[b]);
      }
    } else {
      J_g += J[b] * GaugeBlockJacobian(Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(at[b])), g, gauge_);
      if (jacobians[b] != nullptr) Eigen::Map<RowMajorMatrix>(jacobians[b], m, 3) = J[b] * R;
    }
  }
  if (jacobians[n] != nullptr) Eigen::Map<RowMajorMatrix>(jacobians[n], m, gauge_.size) = J_g;
  return true;
}

}  // namespace obslam
