#include "obslam/solver/tilted_gravity_cost.h"

#include <algorithm>
#include <array>

#include <glog/logging.h>

namespace obslam {

namespace {
// Bounds of the wrapped factors (imu_factor.h, propagated_*_factor.h):
// Evaluate then works on the stack.
constexpr int kMaxResiduals = 9;
constexpr int kMaxBlocks = 4;
constexpr int kBiasSize = 6;

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // Ceres' layout
template <int Cols>
using Rows = Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor, kMaxResiduals, Cols>;
}  // namespace

TiltedGravityCost::TiltedGravityCost(const ceres::CostFunction* wrapped, const std::vector<BlockRole>& roles,
                                     const TiltBiasShift* bias_shift)
    : gravity_dependent_(dynamic_cast<const GravityDependentFactor*>(wrapped)),
      roles_(roles),
      bias_shift_(bias_shift) {
  CHECK(gravity_dependent_ != nullptr) << "TiltedGravityCost: the wrapped factor does not see gravity";
  CHECK(bias_shift_ != nullptr);
  CHECK(gravity_dependent_->gravity() == bias_shift_->g_n) << "TiltedGravityCost: two gravities";
  // The yaw leaves gravity alone only when it is vertical.
  CHECK(bias_shift_->g_n.head<2>().isZero(0.0)) << "TiltedGravityCost: gravity not along the nav frame's z";
  CHECK_EQ(roles_.size(), wrapped->parameter_block_sizes().size());
  CHECK_LE(roles_.size(), static_cast<std::size_t>(kMaxBlocks));
  CHECK_LE(wrapped->num_residuals(), kMaxResiduals);
  for (std::size_t b = 0; b < roles_.size(); ++b) {
    CHECK(roles_[b] != BlockRole::kSurveyedLandmark) << "TiltedGravityCost: a surveyed landmark does not turn";
    if (roles_[b] == BlockRole::kBias) CHECK_EQ(wrapped->parameter_block_sizes()[b], kBiasSize);
  }
  set_num_residuals(wrapped->num_residuals());
  std::vector<int32_t>* sizes = mutable_parameter_block_sizes();
  *sizes = wrapped->parameter_block_sizes();
  sizes->push_back(kTiltedGaugeBlockSize);
}

bool TiltedGravityCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const std::size_t n = roles_.size();
  const double* g = parameters[n];
  const Eigen::Vector3d tilted = bias_shift_->Gravity(g);
  const Eigen::Vector3d shift = bias_shift_->ShiftAt(tilted);
  std::array<std::array<double, kBiasSize>, kMaxBlocks> shifted;
  std::array<const double*, kMaxBlocks> at;
  for (std::size_t b = 0; b < n; ++b) {
    at[b] = parameters[b];
    if (roles_[b] != BlockRole::kBias) continue;
    std::copy(parameters[b], parameters[b] + kBiasSize, shifted[b].begin());
    Eigen::Map<Eigen::Vector3d>(shifted[b].data()) += shift;
    at[b] = shifted[b].data();
  }
  if (jacobians == nullptr) return gravity_dependent_->EvaluateAtGravity(tilted, at.data(), residuals, nullptr, nullptr);

  // A bias block's Jacobian is needed for g's even where Ceres wants none.
  const int m = num_residuals();
  std::array<Rows<kBiasSize>, kMaxBlocks> bias_jacobian;
  std::array<double*, kMaxBlocks> jac;
  for (std::size_t b = 0; b < n; ++b) {
    jac[b] = jacobians[b];
    if (roles_[b] == BlockRole::kBias && jac[b] == nullptr && jacobians[n] != nullptr) {
      bias_jacobian[b].resize(m, kBiasSize);
      jac[b] = bias_jacobian[b].data();
    }
  }
  Rows<3> dr_dg(m, 3);
  if (!gravity_dependent_->EvaluateAtGravity(tilted, at.data(), residuals, jac.data(), dr_dg.data())) return false;
  if (jacobians[n] == nullptr) return true;
  // dr/dg_n + sum over the bias blocks of dr/db_a C_0^T, times d(R^T g_n)/dg.
  for (std::size_t b = 0; b < n; ++b) {
    if (roles_[b] != BlockRole::kBias) continue;
    dr_dg.noalias() += Eigen::Map<const RowMajorMatrix>(jac[b], m, kBiasSize).leftCols<3>() *
                       bias_shift_->C_0.transpose();
  }
  Eigen::Map<RowMajorMatrix>(jacobians[n], m, kTiltedGaugeBlockSize).noalias() =
      dr_dg * bias_shift_->GravityJacobian(g);
  return true;
}

}  // namespace obslam
