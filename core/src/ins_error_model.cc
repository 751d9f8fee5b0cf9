#include "obslam/core/ins_error_model.h"

#include "obslam/core/so3.h"

namespace obslam {

std::string ToString(AttitudeSign sign) {
  return sign == AttitudeSign::kConsistent ? "consistent" : "paper";
}

bool FromString(std::string_view text, AttitudeSign* sign) {
  if (text == "consistent") {
    *sign = AttitudeSign::kConsistent;
  } else if (text == "paper") {
    *sign = AttitudeSign::kPaper;
  } else {
    return false;
  }
  return true;
}

std::string ToString(TransitionOrder order) {
  return order == TransitionOrder::kExact ? "exact" : "first_order";
}

bool FromString(std::string_view text, TransitionOrder* order) {
  if (text == "exact") {
    *order = TransitionOrder::kExact;
  } else if (text == "first_order") {
    *order = TransitionOrder::kFirstOrder;
  } else {
    return false;
  }
  return true;
}

Matrix9d ErrorDynamics(const Eigen::Vector3d& f_n) {
  Matrix9d F = Matrix9d::Zero();
  F.block<3, 3>(kPos, kVel).setIdentity();
  F.block<3, 3>(kVel, kAtt) = Skew(f_n);
  return F;
}

Matrix9d ErrorTransition(const Eigen::Vector3d& f_n, double dt, TransitionOrder order) {
  Matrix9d Phi = Matrix9d::Identity();
  Phi.block<3, 3>(kPos, kVel) = dt * Eigen::Matrix3d::Identity();
  Phi.block<3, 3>(kVel, kAtt) = dt * Skew(f_n);
  if (order == TransitionOrder::kExact) Phi.block<3, 3>(kPos, kAtt) = 0.5 * dt * dt * Skew(f_n);
  return Phi;
}

Matrix9d ErrorTransitionAlong(const Eigen::Vector3d& p0_n, const Eigen::Vector3d& v0_n,
                              const Eigen::Vector3d& p_n, const Eigen::Vector3d& v_n,
                              double dt, const Eigen::Vector3d& g_n) {
  const Eigen::Vector3d S1 = v_n - v0_n - g_n * dt;
  const Eigen::Vector3d S2 = p_n - p0_n - v0_n * dt - 0.5 * g_n * dt * dt;
  Matrix9d Phi = Matrix9d::Identity();
  Phi.block<3, 3>(kPos, kVel) = dt * Eigen::Matrix3d::Identity();
  Phi.block<3, 3>(kPos, kAtt) = Skew(S2);
  Phi.block<3, 3>(kVel, kAtt) = Skew(S1);
  return Phi;
}

Matrix39d RelativePositionJacobianVehicle(const Eigen::Vector3d& r_n, AttitudeSign sign) {
  Matrix39d H = Matrix39d::Zero();
  H.block<3, 3>(0, kPos) = -Eigen::Matrix3d::Identity();
  H.block<3, 3>(0, kAtt) = sign == AttitudeSign::kConsistent ? -Skew(r_n) : Skew(r_n);
  return H;
}

}  // namespace obslam
