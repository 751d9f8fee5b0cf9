#ifndef OBSLAM_CORE_INS_ERROR_MODEL_H_
#define OBSLAM_CORE_INS_ERROR_MODEL_H_

// The INS error-state model (the paper's eqs. 1-2, with one consistent sign).
//
// Error state: dx = (dp, dv, psi, dm_1, ..., dm_L), with
//   dp = p - p_hat, dv = v - v_hat, dm = m - m_hat (nav frame, metres),
//   C_nb = Exp(-psi) C_nb_hat, i.e. C = (I - [psi x]) C_hat to first order.
// Continuous dynamics (flat, non-rotating frame, error-free IMU):
//   dp' = dv,  dv' = [f_n x] psi,  psi' = 0,  dm' = 0,
// so F = [0 I 0; 0 0 [f_n x]; 0 0 0] (vehicle block) and zero for landmarks.
// F is nilpotent (F^3 = 0) and e^{F dt} = I + F dt + F^2 dt^2 / 2 exactly.
//
// Along a trajectory with time-varying f_n(t) the transition keeps the same
// shape: Phi(t, t0) = [I, dt I, [S2 x]; 0, I, [S1 x]; 0, 0, I] with
//   S1 = int_t0^t f_n,  S2 = int_t0^t int_t0^s f_n,
// which follow from the trajectory itself: S1 = v - v0 - g_n dt and
// S2 = p - p0 - v0 dt - g_n dt^2 / 2.
//
// Relative-position measurement z = C_nb^T (m - p) (body frame). With
// r = m - p, its nav-frame residual C_hat z - (m_hat - p_hat) is
//   -dp - [r x] psi + dm   (consistent sign; H = [-I, 0, -[r x], I]).
// The paper prints +[r x] with the same F; kPaper reproduces its tables.
// The body-frame Jacobian is dz = C_hat^T H dx, and a sensor z = h(y) of the
// body-frame vector y = C^T r has dz = J_h(y) C_hat^T H dx.

#include <string>
#include <string_view>

#include <Eigen/Core>

namespace obslam {

// Named offsets into the error state.
inline constexpr int kPos = 0;
inline constexpr int kVel = 3;
inline constexpr int kAtt = 6;
inline constexpr int kVehicleErrorDim = 9;
inline constexpr int LandmarkErrorOffset(int landmark_index) {
  return kVehicleErrorDim + 3 * landmark_index;
}

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix39d = Eigen::Matrix<double, 3, 9>;

// Sign of the attitude term of H.
enum class AttitudeSign {
  kConsistent,  // -[r x]: consistent with F and C = Exp(-psi) C_hat (default).
  kPaper,       // +[r x]: as printed in the paper's eq. 2.
};
std::string ToString(AttitudeSign sign);
bool FromString(std::string_view text, AttitudeSign* sign);

// How the transition over a constant-f interval is formed.
enum class TransitionOrder {
  kExact,       // I + F dt + F^2 dt^2 / 2 (exact, F^3 = 0).
  kFirstOrder,  // I + F dt (the paper's Section 5).
};
std::string ToString(TransitionOrder order);
bool FromString(std::string_view text, TransitionOrder* order);

// Vehicle block of F for nav-frame specific force f_n.
Matrix9d ErrorDynamics(const Eigen::Vector3d& f_n);

// Vehicle block of e^{F dt} for constant f_n.
Matrix9d ErrorTransition(const Eigen::Vector3d& f_n, double dt, TransitionOrder order);

// Exact vehicle transition Phi(t, t0) along a trajectory, from the states at
// both ends (see the header comment); g_n is the gravity vector.
Matrix9d ErrorTransitionAlong(const Eigen::Vector3d& p0_n, const Eigen::Vector3d& v0_n,
                              const Eigen::Vector3d& p_n, const Eigen::Vector3d& v_n,
                              double dt, const Eigen::Vector3d& g_n);

// Vehicle block of the nav-frame relative-position H: [-I, 0, -/+[r x]];
// the landmark block is +I.
Matrix39d RelativePositionJacobianVehicle(const Eigen::Vector3d& r_n, AttitudeSign sign);

}  // namespace obslam

#endif  // OBSLAM_CORE_INS_ERROR_MODEL_H_
