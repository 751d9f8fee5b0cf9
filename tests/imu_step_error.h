#ifndef OBSLAM_TESTS_IMU_STEP_ERROR_H_
#define OBSLAM_TESTS_IMU_STEP_ERROR_H_

// The 15-state error after one ImuStep, by simulation: the true state and
// biases of an error dx about the estimate (p = p_hat + dp, v = v_hat + dv,
// C = Exp(-psi) C_hat, b = b_hat + db), one step of the same readings from
// each, and the error between the results. Its Jacobian at dx = 0 is the
// transition ins_bias_error_model.h states.

#include <Eigen/Core>

#include "obslam/core/imu_integration.h"
#include "obslam/core/imu_sample.h"
#include "obslam/core/ins_bias_error_model.h"
#include "obslam/core/so3.h"

namespace obslam::testing {

struct ImuStepCase {
  NavState x_hat;
  ImuSample reading;  // raw: true + bias
  ImuBiases b_hat;
  double dt = 0.0;
  Eigen::Vector3d g_n = GravityNav(9.81);

  NavState NominalEnd() const {
    return ImuStep(x_hat, reading.omega_b - b_hat.gyro, reading.f_b - b_hat.accel, dt, g_n);
  }
};

inline Eigen::VectorXd ImuStepError(const ImuStepCase& c, const Eigen::VectorXd& dx) {
  NavState x = c.x_hat;
  x.p_n += dx.segment<3>(kPos);
  x.v_n += dx.segment<3>(kVel);
  x.C_nb = Exp(-Eigen::Vector3d(dx.segment<3>(kAtt))) * c.x_hat.C_nb;
  const Eigen::Vector3d b_a = c.b_hat.accel + dx.segment<3>(kAccelBias);
  const Eigen::Vector3d b_g = c.b_hat.gyro + dx.segment<3>(kGyroBias);
  const NavState end = ImuStep(x, c.reading.omega_b - b_g, c.reading.f_b - b_a, c.dt, c.g_n);
  const NavState end_hat = c.NominalEnd();
  Eigen::VectorXd e(15);
  e.segment<3>(kPos) = end.p_n - end_hat.p_n;
  e.segment<3>(kVel) = end.v_n - end_hat.v_n;
  e.segment<3>(kAtt) = -Log(end.C_nb * end_hat.C_nb.transpose());
  e.tail<6>() = dx.tail<6>();
  return e;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_IMU_STEP_ERROR_H_
