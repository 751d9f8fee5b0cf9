#include "obslam/solver/frame_pose_noise.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/so3.h"
#include "obslam/solver/factor_kind.h"
#include "obslam/solver/imu_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"
#include "obslam/solver/propagated_landmark_factor.h"
#include "obslam/solver/propagated_reprojection_factor.h"
#include "propagated_pose.h"

namespace obslam {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
// At most 3 rows (the factors' residuals), on the stack.
template <int Cols>
using Rows = Eigen::Matrix<double, Eigen::Dynamic, Cols, Eigen::RowMajor, 3, Cols>;

const ImuPreintegration* DeltaOf(const ceres::CostFunction& factor) {
  if (const auto* pixel = dynamic_cast<const PropagatedReprojectionFactor*>(&factor)) return pixel->delta().get();
  if (const auto* landmark = dynamic_cast<const PropagatedLandmarkFactor*>(&factor)) return landmark->delta().get();
  return nullptr;
}

// Sigma_t = M Sigma M^T of the header, at the frame's pose.
Matrix6d FramePoseCovariance(const ImuPreintegration& delta, const internal::PropagatedPose& pose,
                             const Eigen::Matrix3d& C_k) {
  Eigen::Matrix<double, 6, 9> M = Eigen::Matrix<double, 6, 9>::Zero();
  M.block<3, 3>(0, 6) = C_k;
  M.block<3, 3>(3, 0) = -pose.C_t * Exp(pose.phi).transpose();
  return M * delta.covariance() * M.transpose();
}

}  // namespace

std::optional<double> FramePoseNoiseShare(const ceres::CostFunction& factor, double const* const* parameters) {
  const ImuPreintegration* delta = DeltaOf(factor);
  if (delta == nullptr) return std::nullopt;
  const int m = factor.num_residuals();  // 2 or 3
  Eigen::Matrix<double, 3, 1> r;
  Rows<kNavStateAmbientSize> J_x(m, kNavStateAmbientSize);
  Rows<6> J_b(m, 6);
  Rows<3> J_m(m, 3);
  double* jacobians[3] = {J_x.data(), J_b.data(), J_m.data()};
  if (!factor.Evaluate(parameters, r.data(), jacobians)) return std::nullopt;
  // dr/d(dp_k, dv_k, psi_k) = [J_p, T J_p, J_p [a x] + J_psi] (propagated_pose.h).
  const Rows<9> J_k = J_x * NavStateManifold::FullPlusJacobian(parameters[0]);
  const NavState x_k = FromBlock(parameters[0]);
  const internal::PropagatedPose pose =
      internal::Propagate(x_k, BiasesFromBlock(parameters[1]), *delta, Eigen::Vector3d::Zero());
  Rows<6> J(m, 6);
  J.leftCols<3>() = J_k.leftCols<3>();
  J.rightCols<3>() = J_k.middleCols<3>(6) - J_k.leftCols<3>() * Skew(pose.a_n);
  return (J * FramePoseCovariance(*delta, pose, x_k.C_nb) * J.transpose()).trace() / m;
}

FramePoseNoise FramePoseNoiseOf(const SmootherProblem& p) {
  std::vector<double> shares;
  std::vector<double*> blocks;
  for (ceres::ResidualBlockId id : p.factors(FactorKind::kPropagatedObservation)) {
    p.problem().GetParameterBlocksForResidualBlock(id, &blocks);
    const std::optional<double> share =
        FramePoseNoiseShare(*p.problem().GetCostFunctionForResidualBlock(id), blocks.data());
    if (share) shares.push_back(*share);
  }
  FramePoseNoise noise;
  noise.observations = shares.size();
  if (shares.empty()) return noise;
  const auto middle = shares.begin() + static_cast<std::ptrdiff_t>(shares.size() / 2);
  std::nth_element(shares.begin(), middle, shares.end());
  noise.median_share = *middle;
  noise.largest_share = *std::max_element(shares.begin(), shares.end());
  return noise;
}

std::optional<std::string> FramePoseNoiseWarning(const FramePoseNoise& noise, double keyframe_interval_s) {
  if (noise.observations == 0 || !(noise.median_share > kFramePoseNoiseShare)) return std::nullopt;
  char text[480];
  std::snprintf(text, sizeof(text),
                "the keyframe interval (%.3g s) takes the IMU between a keyframe and its frames as exact, but its "
                "noise over the interval adds a median %.0f%% (largest %.0f%%) to the variance the camera's noise "
                "states for the %zu observations between keyframes, which are weighted as if it added nothing: a "
                "shorter --keyframe_interval weights them as they are",
                keyframe_interval_s, 100.0 * noise.median_share, 100.0 * noise.largest_share, noise.observations);
  return std::string(text);
}

}  // namespace obslam
