#ifndef OBSLAM_CORE_SO3_H_
#define OBSLAM_CORE_SO3_H_

// SO(3) helpers on Eigen.
//
//   Skew(w) v = w x v.
//   Exp(phi) = I + sin|phi|/|phi| [phi x] + (1 - cos|phi|)/|phi|^2 [phi x]^2  (Rodrigues).
//   Log(Exp(phi)) = phi for |phi| < pi; Log returns the rotation vector with norm in [0, pi].
//   RightJacobian(phi): Exp(phi + d) = Exp(phi) Exp(Jr(phi) d) + O(|d|^2).
//
// Attitude as roll-pitch-yaw (radians), for C_nb mapping the FLU body frame to
// the ENU navigation frame:
//   C_nb = Rz(yaw) Ry(pitch) Rx(roll),
// so yaw is the angle of the body x axis from east, counter-clockwise about up;
// roll = pitch = yaw = 0 means body forward = east, left = north, up = up.
// Each angle is a right-handed rotation about its axis, so in FLU a positive
// pitch (about body y, left) lowers the nose and a positive roll (about body
// x, forward) raises the left side.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace obslam {

Eigen::Matrix3d Skew(const Eigen::Vector3d& w);

Eigen::Matrix3d Exp(const Eigen::Vector3d& phi);

// Rotation vector of a rotation matrix (which must be orthonormal with det +1).
// Accurate near the identity and near |phi| = pi.
Eigen::Vector3d Log(const Eigen::Matrix3d& R);

Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& phi);

// rpy = (roll, pitch, yaw) in radians.
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);
// Inverse of RotationFromRpy with pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& C_nb);

// d rpy / d theta for a nav-frame rotation C' = Exp(theta) C at C =
// RotationFromRpy(rpy): the inverse of E = [Rz Ry e_x, Rz e_y, e_z] (the roll,
// pitch and yaw axes in the nav frame), singular at pitch = +-90 deg. With the
// attitude error psi (C = Exp(-psi) C_hat) the roll, pitch and yaw errors are
// -M psi, their covariance M P_psi M^T.
Eigen::Matrix3d RpyJacobianOfNavRotation(const Eigen::Vector3d& rpy);

// Nearest rotation matrix (polar factor); used to re-orthonormalise after long
// products.
Eigen::Matrix3d Orthonormalize(const Eigen::Matrix3d& R);

}  // namespace obslam

#endif  // OBSLAM_CORE_SO3_H_
