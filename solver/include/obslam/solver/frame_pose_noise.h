#ifndef OBSLAM_SOLVER_FRAME_POSE_NOISE_H_
#define OBSLAM_SOLVER_FRAME_POSE_NOISE_H_

// The IMU noise that the observations between keyframes leave out
// (smoother_options.h: keyframe_interval_s). Their factors carry the frame's
// pose forward from its keyframe through the preintegrated IMU taken as exact
// (propagated_pose.h), so the preintegration's own covariance Sigma of
// (d_theta, d_v, d_p) (imu_preintegration.h) adds to the whitened residual's
// covariance, which the factor takes as I, the amount
//   A = J Sigma_t J^T,  Sigma_t = M Sigma M^T,  M = [0, 0, C_k; -C_t Exp(phi)^T, 0, 0],
// J = [dr/d(dp_t), dr/d(psi_t)] (m x 6), since to first order dp_t = C_k d_p
// and, from C_t = C_k dR Exp(d_theta) Exp(phi) = C_t Exp(Exp(phi)^T d_theta),
// psi_t = -C_t Exp(phi)^T d_theta (C = Exp(-psi) C_hat, ins_error_model.h;
// phi the gyro-bias correction, propagated_pose.h). Its share of the
// variance the factor states is tr(A) / m; the factor's weights are 1 + share
// times too large, and where the share is large they overstate what the
// frames' observations know.

#include <optional>
#include <string>

#include <ceres/cost_function.h>

#include "obslam/solver/smoother_problem.h"

namespace obslam {

// tr(A) / m for one factor of an observation between keyframes
// (PropagatedReprojectionFactor or PropagatedLandmarkFactor) at its blocks
// (x_k, b_k, m); none for another factor, or where it cannot be evaluated.
std::optional<double> FramePoseNoiseShare(const ceres::CostFunction& factor, double const* const* parameters);

// Over p's factors of observations between keyframes at p's estimate
// (summary.json: frame_pose_noise).
struct FramePoseNoise {
  std::size_t observations = 0;  // those that evaluate; 0 without frames
  double median_share = 0.0;
  double largest_share = 0.0;
};
FramePoseNoise FramePoseNoiseOf(const SmootherProblem& p);

// A median share above this (the frames' observations weighted 1.1 times
// and more what their poses allow) is warned about. Measured on the EuRoC
// V1_02 monocular prior draw (refine, the IMU's noise estimated at 7-9 times
// its datasheet's): at intervals of 0.2, 0.5 and 1 s the median share is 4%,
// 17% and 68%, and the position RMSE 6.0, 7.2 and 9.5 cm against 5.6 cm
// with a keyframe per frame.
inline constexpr double kFramePoseNoiseShare = 0.1;

// The warning when the median share exceeds kFramePoseNoiseShare, naming
// the keyframe interval [s] that left the frames; none otherwise.
std::optional<std::string> FramePoseNoiseWarning(const FramePoseNoise& noise, double keyframe_interval_s);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_FRAME_POSE_NOISE_H_
