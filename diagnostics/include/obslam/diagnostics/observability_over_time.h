#ifndef OBSLAM_DIAGNOSTICS_OBSERVABILITY_OVER_TIME_H_
#define OBSLAM_DIAGNOSTICS_OBSERVABILITY_OVER_TIME_H_

// Observability over time: the marginal standard deviation of the first
// state's position, attitude (roll, pitch, yaw: the components of psi) and of
// the two weakest observable modes, implied by the measurement rows gathered
// up to time t, for the time-varying TOM (the linearised real system) and for
// the paper's frozen geometry.
//
// Rows at every camera epoch t_k, for each landmark l seen, over (x0, dm):
//   time_varying  H(r_kl) Phi(t_k, t_0) | I,  r_kl = m_l - p(t_k)
//   pwcs          H(r_jl) Phi(t_k, t_0) | I,  r_jl = m_l - p(t_j), t_j the start of
//                 the PWCS segment holding t_k (the paper's frozen r; within a
//                 segment Phi = (I + F tau + F^2 tau^2 / 2) Phi_j, so these
//                 rows span the PWCS TOM's rows and share its null space)
// whitened by the camera's noise sigma (relative_position: position_noise;
// the range/bearing/elevation sensor: range_noise, its relative-position
// scale). A pinhole camera's pixel gives the bearing rows
//   time_varying  M(rho_kl) [H(r_kl) Phi(t_k, t_0) | I],  rho_kl = m_l - (p(t_k) + C_nb r_bc)
// (tom_rows.h: M the unit directions across the ray from the camera centre,
// over the range: radians per metre), whitened by the bearing noise
// pixel_noise / f (f the geometric mean of fu and fv, averaged over the
// cameras: the pixel noise near the image centre, as an angle); the PWCS
// analysis is not applied to them. The rows are added to a prior information P0^-1 (the flight's prior on x0, else
// 100 m, 10 m/s, 1 rad per axis; the landmark prior of dataset.yaml or the
// scenario, else 10 km per landmark axis: a tighter one gives yaw information
// through distant landmarks). With the
// landmarks eliminated (O(L) per time), Sigma_x0(t) = S(t)^-1, S the Schur
// complement on x0, and the standard deviation of a unit combination c of
// x0 is sqrt(c^T Sigma_x0 c). An unobservable one keeps its prior value, or
// falls to what the priors along the rest of its null vector give (yaw's
// turns p0 and v0 about the vertical: down to 1 / sqrt(1/s_psi^2 +
// |e_z x v0|^2/s_v^2 + |e_z x p0|^2/s_p^2) once the data fix the rest); an
// observable one falls when a manoeuvre makes it so. The weakest observable
// modes: the generalised eigenvectors of S(end) against the prior with the
// smallest eigenvalues of at least 2 (the rows add at least the prior's
// information; below that a direction is held by the priors alone), from the
// time-varying rows.
//
// With `biases`, x0 is (dp, dv, psi, db_a, db_g) of ins_bias_error_model.h,
// Phi chained between the epochs (BiasedErrorTransitionAlong), the bias
// prior that of dataset.yaml or the scenario, and the directions include the
// bias axes: when each accelerometer and gyro bias component becomes
// observable (at constant attitude the accelerometer bias across gravity
// never does: it trades against roll and pitch).

#include <optional>
#include <string>
#include <vector>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/diagnostics/observability_analysis.h"

namespace obslam {

struct OverTimeOptions {
  int max_points = 200;     // sample times per analysis
  double noise = 0.1;       // [m] whitening of the relative-position rows
  double bearing_noise_rad = 1e-3;  // [rad] whitening of the bearing rows
  double prior_position_m = 100.0;
  double prior_velocity_mps = 10.0;
  double prior_attitude_rad = 1.0;
  double prior_landmark_m = 1e4;
  bool biases = false;
  double prior_accel_bias = 0.5;   // [m/s^2], with biases
  double prior_gyro_bias = 0.05;   // [rad/s], with biases
  AttitudeSign sign = AttitudeSign::kConsistent;
};

struct OverTimeRow {
  double t_s = 0.0;       // from the first state
  std::string analysis;   // "time_varying" or "pwcs"
  std::string direction;  // position_x/y/z, roll, pitch, yaw, [accel_bias_x/y/z, gyro_bias_x/y/z,] weakest_observable_1/2
  double std = 0.0;
  std::string unit;
};

struct ObservabilityOverTime {
  std::vector<OverTimeRow> rows;
  // "yaw (pwcs): below half its prior from t = 50.0 s", per direction and
  // analysis
  std::vector<std::string> notes;
};

// The options of a flight with this camera, first-state prior, landmark
// prior variance [m^2] and bias prior; the defaults above where they are
// absent or zero (a noise-free simulation).
OverTimeOptions OverTimeOptionsOf(const CameraSpec& camera, const std::optional<PriorSpec>& prior,
                                  const std::optional<double>& landmark_prior_var, bool biases,
                                  const std::optional<BiasPriorSpec>& bias_prior);

ObservabilityOverTime ComputeObservabilityOverTime(const ObservedFlight& flight, const OverTimeOptions& options);

// The CSV of the rows: "#t [s],analysis,direction,std,unit".
std::string OverTimeCsv(const ObservabilityOverTime& over_time);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_OBSERVABILITY_OVER_TIME_H_
