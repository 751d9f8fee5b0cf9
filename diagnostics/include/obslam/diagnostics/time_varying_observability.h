#ifndef OBSLAM_DIAGNOSTICS_TIME_VARYING_OBSERVABILITY_H_
#define OBSLAM_DIAGNOSTICS_TIME_VARYING_OBSERVABILITY_H_

// The time-varying TOM along the true trajectory: for every observation of
// landmark l at camera time t_k, the rows
//   [H(r_kl) Phi(t_k, t_0) | I in dm_l],   r_kl = m_l - p(t_k),
// with the exact transition Phi(t_k, t_0) of ins_error_model.h. Nothing is
// frozen: this is the linearisation of the real system about the truth.
//
// Expected (DESIGN.md): nullity exactly 4 whenever every segment sees a
// landmark at three or more times — the three translations and the rotation
// about gravity, N_yaw = [u x p0; u x v0; -u; u x m_1; ...], u = (0, 0, 1) —
// plus 3 for every landmark never seen. Rotating the whole world about the
// gravity axis changes no IMU reading and no body-frame observation, so no
// manoeuvre makes yaw observable from relative observations.
//
// The rows use the nav-frame relative-position form for either sensor: the
// body-frame Jacobian of a sensor is M H with M = C^T or J_h(y) C^T invertible
// (camera_model.h), which changes singular values but not the null space.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/ins_bias_error_model.h"
#include "obslam/core/ins_error_model.h"
#include "obslam/core/observation_schedule.h"
#include "obslam/core/trajectory.h"
#include "obslam/diagnostics/tom_rows.h"

namespace obslam {

void AppendTimeVaryingTomRows(const Trajectory& trajectory,
                              const std::vector<Eigen::Vector3d>& landmarks_n,
                              const ObservationSchedule& schedule, AttitudeSign sign,
                              TomRows* sink);

// The same rows along a flight given as states (an estimate, at the
// linearisation point of a batch problem): Phi(t_k, t_0) follows from the
// states at both ends (ins_error_model.h), r_kl = m_l - p_k. With camera
// centres r_bc (pixel tracks), the rows are bearing rows (tom_rows.h):
// M(rho) [H(r_kl) Phi | I], rho = r_kl - C_nb r_bc the ray from the camera
// centre, M(rho) = [e1 e2]^T / |rho| with e1, e2 orthonormal and normal to rho.
struct StateEpoch {
  TimeNs t_ns = 0;
  NavState state;
  std::vector<int> landmarks;  // indices into landmarks_n
  // Empty, or per landmark the centre of the camera that saw it, in the body
  // frame [m] (bearing rows).
  std::vector<Eigen::Vector3d> r_bc;
};
Eigen::Matrix<double, 2, 3> BearingProjection(const Eigen::Vector3d& rho_n);
void AppendTimeVaryingTomRows(const StateEpoch& first, const std::vector<StateEpoch>& epochs,
                              const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& g_n,
                              AttitudeSign sign, TomRows* sink);

// With constant IMU bias errors in the state, x0 = (dp, dv, psi, db_a, db_g)
// (ins_bias_error_model.h), the rows are [H(r_kl) Phi_15(t_k, t_0)_{1:9} | I in
// dm_l], Phi_15 chained over the IMU steps of the trajectory at imu_rate_hz
// (BiasedErrorTransitionAlong per step; its (dp, dv, psi) block is the exact
// transition above whatever the step, the bias columns are those of the IMU
// held over each step, as the IMU factors integrate them). Only the
// consistent attitude sign: the bias model has no paper-sign variant.
void AppendBiasedTimeVaryingTomRows(const Trajectory& trajectory, const std::vector<Eigen::Vector3d>& landmarks_n,
                                    const ObservationSchedule& schedule, double imu_rate_hz, BiasedTomRows* sink);
// Along a flight given as states, one step per interval between epochs (the
// bias columns of an IMU held between them: exact in (dp, dv, psi), an
// approximation of the bias columns at the camera rate).
void AppendBiasedTimeVaryingTomRows(const StateEpoch& first, const std::vector<StateEpoch>& epochs,
                                    const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& g_n,
                                    BiasedTomRows* sink);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_TIME_VARYING_OBSERVABILITY_H_
