#include "filter_alignment.h"

#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "inertial_alignment.h"
#include "pixel_alignment.h"
#include "obslam/core/camera_model.h"
#include "obslam/core/so3.h"
#include "obslam/core/text_table.h"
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
  WindowIntegrator from_r(d, t_r);
  for (std::size_t j = first; j < obs.size() && obs[j].t_ns <= window_end;) {
    const TimeNs t_k = obs[j].t_ns;
    const WindowDeltas w = from_r.To(t_k);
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

}  // namespace

AlignmentUnknowns AlignmentUnknownsAtR(const NavState& x, const WindowDeltas& to_r,
                                       const Eigen::Matrix<double, 6, 1>& db, const Eigen::Vector3d& g_n) {
  const ImuDeltas d = to_r.Corrected(db);
  const Eigen::Matrix3d RtCt = d.R.transpose() * x.C_nb.transpose();
  AlignmentUnknowns f;
  f.ab << RtCt * (x.v_n + g_n * d.T) + d.R.transpose() * d.v, RtCt * g_n;
  f.J.setZero();
  f.J.block<3, 3>(0, 3) = RtCt;
  f.J.block<3, 3>(0, 6) = -RtCt * Skew(x.v_n + g_n * d.T);
  f.J.block<3, 3>(3, 6) = -RtCt * Skew(g_n);
  const Eigen::Matrix<double, 6, 1> from_lin = db - to_r.linearized_at;
  const Eigen::Matrix<double, 3, 6> J_R =
      RightJacobian(to_r.bias_jacobian.topRows<3>() * from_lin) * to_r.bias_jacobian.topRows<3>();
  const Eigen::Matrix<double, 3, 6> J_v = to_r.bias_jacobian.middleRows<3>(3);
  f.J.block<3, 6>(0, 9) = Skew(f.ab.head<3>()) * J_R + d.R.transpose() * J_v;
  f.J.block<3, 6>(3, 9) = Skew(f.ab.tail<3>()) * J_R;
  return f;
}

Eigen::MatrixXd FuseWithPrior(const TiltVelocityAlignment& aligned, const WindowDeltas& to_r, const Eigen::Vector3d& g_n,
                              const NavState& x0, const Eigen::Matrix<double, 9, 9>& P0, NavState* start,
                              Eigen::Matrix<double, 6, 1>* db) {
  const int nb = aligned.estimates_biases() ? 6 : 0;
  const int n = 9 + nb, m = 6 + nb;
  const Eigen::MatrixXd& H = aligned.information;
  Eigen::MatrixXd prior_information = Eigen::MatrixXd::Zero(n, n);
  prior_information.topLeftCorner<9, 9>() = P0.inverse();
  Eigen::MatrixXd information = prior_information;
  *db = aligned.bias_correction;
  for (int iteration = 0; iteration < kAlignmentIterations; ++iteration) {
    const NavState& x = *start;
    const AlignmentUnknowns f = AlignmentUnknownsAtR(x, to_r, *db, g_n);
    Eigen::VectorXd r_a(m);
    r_a << f.ab - aligned.ab, (*db - aligned.bias_correction).head(nb);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
    J.topLeftCorner(6, n) = f.J.leftCols(n);
    J.bottomRightCorner(nb, nb).setIdentity();
    Eigen::VectorXd r_p = Eigen::VectorXd::Zero(n);
    r_p << x0.p_n - x.p_n, x0.v_n - x.v_n, -Log(x0.C_nb * x.C_nb.transpose()), Eigen::VectorXd::Zero(nb);
    information = J.transpose() * H * J + prior_information;
    const Eigen::VectorXd dx = information.ldlt().solve(prior_information * r_p - J.transpose() * H * r_a);
    start->p_n += dx.segment<3>(0);
    start->v_n += dx.segment<3>(3);
    start->C_nb = Exp(-Eigen::Vector3d(dx.segment<3>(6))) * start->C_nb;
    db->head(nb) += dx.tail(nb);
    if (dx.cwiseAbs().maxCoeff() < 1e-12) break;
  }
  return information;
}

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
  const Eigen::Vector3d g_n = d.config.gravity_n();

  // The deltas from t0 to r, and the prior carried to r.
  const NavState x_r = DeltasFrom(d, t0, t_r).deltas.Predict(x0, g_n);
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
    start.untriangulated_tracks = window.untriangulated_tracks;
    start.start_tracks = std::move(window.start_tracks);
  } else {
    aligned = AlignAtFirstEpoch(d, first, x_r, window_end, target_tilt_sigma, &start.observations, &start.window_end);
    if (!aligned) {
      *why = "the " + std::to_string(start.observations) + " observations of the first " + FormatG(window_s, 3) +
             " s do not determine the gravity seen in the body (landmarks seen at fewer than three times, or |b| "
             "not within 20% of g)";
      return std::nullopt;
    }
  }
  // From the aligned state at r, carried back to t0 through the IMU, at the
  // biases it estimated.
  const WindowDeltas to_r = WindowIntegrator(d, t0, aligned->bias_correction).To(t_r);
  const NavState before = to_r.deltas.PredictBackward(aligned->x_r, g_n);
  start.x0 = x0;
  start.x0.C_nb = before.C_nb;
  start.x0.v_n = before.v_n;
  Eigen::Matrix<double, 6, 1> db;
  const Eigen::MatrixXd information = FuseWithPrior(*aligned, to_r, g_n, x0, P0, &start.x0, &db);
  start.P0 = information.ldlt().solve(Eigen::MatrixXd::Identity(information.rows(), information.cols()));
  start.P0 = 0.5 * (start.P0 + start.P0.transpose()).eval();
  if (aligned->estimates_biases()) start.biases = CorrectedBiases(d.config.initial_biases(), db);
  return start;
}

}  // namespace obslam::internal
