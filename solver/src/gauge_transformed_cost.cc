#include "obslam/solver/gauge_transformed_cost.h"

#include <algorithm>
#include <array>

#include <glog/logging.h>

#include "obslam/solver/gauge_block.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

namespace {
// Bounds of the factors it may wrap (prior_factors.h, landmark_factor.h,
// imu_factor.h, the propagated_*_factor.h, which the solve form takes through
// tilted_gravity_cost.h instead): Evaluate then works on the stack.
constexpr int kMaxResiduals = 9;
constexpr int kMaxBlocks = 4;
constexpr int kMaxBlockSize = kNavStateAmbientSize;

template <int MaxCols>
using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxResiduals, MaxCols>;
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // Ceres' layout
}  // namespace

GaugeTransformedCost::GaugeTransformedCost(const ceres::CostFunction* wrapped, const std::vector<BlockRole>& roles,
                                           const GaugeBlockSpec& gauge, const TiltBiasShift* bias_shift)
    : wrapped_(wrapped), roles_(roles), gauge_(gauge), bias_shift_(bias_shift) {
  CHECK_EQ(roles_.size(), wrapped_->parameter_block_sizes().size());
  CHECK_LE(roles_.size(), static_cast<std::size_t>(kMaxBlocks));
  CHECK_LE(wrapped_->num_residuals(), kMaxResiduals);
  for (int32_t size : wrapped_->parameter_block_sizes()) CHECK_LE(size, kMaxBlockSize);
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
  std::array<std::array<double, kMaxBlockSize>, kMaxBlocks> moved;
  std::array<const double*, kMaxBlocks> at;
  for (std::size_t b = 0; b < n; ++b) {
    at[b] = parameters[b];
    double* y = moved[b].data();
    if (Shifted(roles_[b])) {
      std::copy(parameters[b], parameters[b] + sizes[b], y);
      Eigen::Map<Eigen::Vector3d>(y) += bias_shift_->Shift(g);
    } else if (!MovedByGauge(roles_[b])) {
      continue;
    } else if (roles_[b] == BlockRole::kNavState) {
      const NavStateBlock x = ToBlock(G.Apply(FromBlock(parameters[b])));
      std::copy(x.begin(), x.end(), y);
    } else {
      const Eigen::Vector3d m_moved = G.Apply(Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(parameters[b])));
      std::copy(m_moved.data(), m_moved.data() + 3, y);
    }
    at[b] = y;
  }
  if (jacobians == nullptr) return wrapped_->Evaluate(at.data(), residuals, nullptr);

  const int m = num_residuals();
  std::array<Jacobian<kMaxBlockSize>, kMaxBlocks> J;
  std::array<double*, kMaxBlocks> jac;
  for (std::size_t b = 0; b < n; ++b) {
    J[b].resize(m, sizes[b]);
    jac[b] = J[b].data();
  }
  if (!wrapped_->Evaluate(at.data(), residuals, jac.data())) return false;

  Jacobian<kTiltedGaugeBlockSize> J_g = Jacobian<kTiltedGaugeBlockSize>::Zero(m, gauge_.size);
  const Eigen::Matrix3d& R = G.R;
  for (std::size_t b = 0; b < n; ++b) {
    if (Shifted(roles_[b])) J_g.noalias() += J[b].leftCols<3>() * bias_shift_->Jacobian(g);  // b_a's columns first
    if (!MovedByGauge(roles_[b])) {
      if (jacobians[b] != nullptr) Eigen::Map<RowMajorMatrix>(jacobians[b], m, sizes[b]) = J[b];
      continue;
    }
    if (roles_[b] == BlockRole::kNavState) {
      // Tangent Jacobian at the moved state, then chained.
      Jacobian<kNavStateTangentSize> J_t(m, kNavStateTangentSize);
      J_t.noalias() = J[b] * NavStateManifold::FullPlusJacobian(at[b]);
      J_g.noalias() += J_t * GaugeBlockJacobian(FromBlock(at[b]), g, gauge_);
      if (jacobians[b] != nullptr) {
        for (int i = 0; i < 3; ++i) J_t.middleCols<3>(3 * i) = J_t.middleCols<3>(3 * i) * R;
        Eigen::Map<RowMajorMatrix>(jacobians[b], m, kNavStateAmbientSize).noalias() =
            J_t * NavStateManifold::FullMinusJacobian(parameters[b]);
      }
    } else {
      J_g.noalias() += J[b] * GaugeBlockJacobian(Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(at[b])), g, gauge_);
      if (jacobians[b] != nullptr) Eigen::Map<RowMajorMatrix>(jacobians[b], m, 3).noalias() = J[b] * R;
    }
  }
  if (jacobians[n] != nullptr) Eigen::Map<RowMajorMatrix>(jacobians[n], m, gauge_.size) = J_g;
  return true;
}

}  // namespace obslam
