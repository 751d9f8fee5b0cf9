#include "filter_alignment.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "inertial_alignment.h"
#include "pixel_alignment.h"
#include "obslam/core/camera_model.h"
#include "obslam/core/so3.h"
#include "obslam/core/text_table.h"
#include "obslam/solver/imu_preintegration.h"
#include "obslam/solver/landmark_factor.h"

namespace obslam::internal {

namespace {

constexpr int kAlignmentIterations = 10;

// The alignment at r = the first observation epoch at or after t0 from the
// epochs up to `window_end`, stopping at the first whose tilt sigma is at
// most target_tilt_sigma; *used and *used_until say which it took.
std::optional<TiltVelocityAlignment> AlignAtFirstEpoch(const Dataset& d, std::size_t first, const NavState& x_r,
                                                       TimeNs window_end, double target_tilt_sigma, int* used,
                                                       TimeNs* used_until) {
  const std::vector<Observation>& obs = d.observations;
  const TimeNs t_r = obs[first].t_ns;
  TiltVelocityLeastSquares ls;
  std::optional<TiltVelocityAlignment> aligned;
  *used = 0;
  *used_until = t_r;
  for (std::size_t j = first; j < obs.size() && obs[j].t_ns <= window_end;) {
    const TimeNs t_k = obs[j].t_ns;
    const WindowDeltas w = DeltasFrom(d, t_r, t_k);
    for (; j < obs.size() && obs[j].t_ns == t_k; ++j, ++*used) {
      const Eigen::Vector3d y_b = BodyVectorFromMeasurement(d.config.camera.model, obs[j].z);
      ls.Add(obs[j].landmark_id, w.deltas, y_b, BodyVectorCovariance(d.config.camera, y_b), w.covariance);
    }
    *used_until = t_k;
    aligned = ls.Solve(x_r, d.config.gravity);
    if (aligned && aligned->tilt_sigma <= target_tilt_sigma) break;
  }
  return aligned;
}

// Gauss-Newton on |f(x) - (a, b)|^2_H + |x0 (-) x|^2_{P0^-1} from `start`,
// with f(x) = (C_r^T v_r, C_r^T g_n) at r, C_r = C dR, v_r = v + g_n T + C dv
// (`to_r`: the deltas from t0 to r) and x (+) dx = (p + dp, v + dv,
// Exp(-psi) C). With C^T = C_hat^T Exp(psi),
//   d(C_r^T v_r) = dR^T C^T (dv - [(v + g_n T) x] psi),
//   d(C_r^T g_n) = -dR^T C^T [g_n x] psi.
// The prior's velocity, with the aligned body velocity, is yaw information.
// Returns the information at the minimum.
Eigen::Matrix<double, 9, 9> FuseWithPrior(const TiltVelocityAlignment& aligned, const ImuDeltas& to_r,
                                          const Eigen::Vector3d& g_n, const NavState& x0,
                                          const Eigen::Matrix<double, 9, 9>& P0, NavState* start) {
  const Eigen::Matrix<double, 9, 9> prior_information = P0.inverse();
  const Eigen::Matrix<double, 6, 6>& H = aligned.ab_information;
  Eigen::Matrix<double, 9, 9> information = prior_information;
  for (int iteration = 0; iteration < kAlignmentIterations; ++iteration) {
    const NavState& x = *start;
    const Eigen::Matrix3d RtCt = to_r.R.transpose() * x.C_nb.transpose();
    Eigen::Matrix<double, 6, 1> r_a;
    r_a << RtCt * (x.v_n + g_n * to_r.T) + to_r.R.transpose() * to_r.v - aligned.ab.head<3>(),
        RtCt * g_n - aligned.ab.tail<3>();
    Eigen::Matrix<double, 6, 9> J = Eigen::Matrix<double, 6, 9>::Zero();
    J.block<3, 3>(0, 3) = RtCt;
    J.block<3, 3>(0, 6) = -RtCt * Skew(x.v_n + g_n * to_r.T);
    J.block<3, 3>(3, 6) = -RtCt * Skew(g_n);
    Eigen::Matrix<double, 9, 1> r_p;
    r_p << x0.p_n - x.p_n, x0.v_n - x.v_n, -Log(x0.C_nb * x.C_nb.transpose());
    information = J.transpose() * H * J + prior_information;
    const Eigen::Matrix<double, 9, 1> dx = information.ldlt().solve(prior_information * r_p - J.transpose() * H * r_a);
    start->p_n += dx.segment<3>(0);
    start->v_n += dx.segment<3>(3);
    start->C_nb = Exp(-Eigen::Vector3d(dx.segment<3>(6))) * start->C_nb;
    if (dx.cwiseAbs().maxCoeff() < 1e-12) break;
  }
  return information;
}

}  // namespace

std::optional<FilterStart> AlignFilterStart(const Dataset& d, const NavState& x0, const Eigen::Matrix<double, 9, 9>& P0,
                                            double window_s, double target_tilt_sigma,
                                            const std::optional<BiasPriorSpec>& bias_prior, std::string* why) {
  const bool pixels = d.config.camera.model == CameraModel::kPinhole;
  const TimeNs t0 = d.imu.front().t_ns, t_last = d.imu.back().t_ns;
  // The first camera epoch r within the IMU log.
  const auto first_within = [&](const auto& rows) -> std::optional<std::pair<std::size_t, TimeNs>> {
    std::size_t first = 0;
    while (first < rows.size() && rows[first].t_ns < t0) ++first;
    if (first == rows.size() || rows[first].t_ns >= t_last) return std::nullopt;
    return std::pair(first, rows[first].t_ns);
  };
  const auto r = pixels ? first_within(d.pixel_observations) : first_within(d.observations);
  if (!r) {
    *why = "no observations within the IMU log";
    return std::nullopt;
  }
  const auto [first, t_r] = *r;
  if (pixels && d.config.camera.pinhole_cameras.size() < 2) {
    *why = "monocular pixel tracks: the alignment takes tracks seen by two cameras at once (a stereo pair)";
    return std::nullopt;
  }
  const ImuBiases b = d.config.initial_biases();
  const Eigen::Vector3d g_n = d.config.gravity_n();

  // The prior carried to r, and the deltas from t0 to r.
  ImuDeltas to_r;
  NavState x_r = x0;
  if (t_r > t0) {
    const ImuPreintegration pre =
        ImuPreintegration::Between(d.imu, t0, t_r, b, ImuNoise{d.config.imu.accel_noise, d.config.imu.gyro_noise});
    to_r.Append(pre, b);
    x_r = pre.Predict(x0, b, g_n);
  }
  FilterStart start;
  const TimeNs window_end = std::min(t_last, t_r + FromSeconds(window_s));
  std::optional<TiltVelocityAlignment> aligned;
  if (pixels) {
    PixelWindow window;
    aligned = AlignWithPixelTracks(d, first, x_r, window_end, target_tilt_sigma, bias_prior, &window, why);
    if (!aligned) return std::nullopt;
    start.observations = window.pixels;
    start.window_end = window.until;
    start.mismatched_tracks = window.mismatched_tracks;
  } else {
    aligned = AlignAtFirstEpoch(d, first, x_r, window_end, target_tilt_sigma, &start.observations, &start.window_end);
    if (!aligned) {
      *why = "the " + std::to_string(start.observations) + " observations of the first " + FormatG(window_s, 3) +
             " s do not determine the gravity seen in the body (landmarks seen at fewer than three times, or |b| "
             "not within 20% of g)";
      return std::nullopt;
    }
  }
  // From the aligned state at r, carried back to t0 through the IMU.
  start.x0 = x0;
  start.x0.C_nb = aligned->x_r.C_nb * to_r.R.transpose();
  start.x0.v_n = aligned->x_r.v_n - g_n * to_r.T - start.x0.C_nb * to_r.v;
  const Eigen::Matrix<double, 9, 9> information = FuseWithPrior(*aligned, to_r, g_n, x0, P0, &start.x0);
  start.P0 = information.ldlt().solve(Eigen::Matrix<double, 9, 9>::Identity());
  start.P0 = 0.5 * (start.P0 + start.P0.transpose()).eval();
  return start;
}

}  // namespace obslam::internal
