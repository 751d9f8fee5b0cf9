#include "pixel_alignment.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <glog/logging.h>

#include "obslam/core/chi_square.h"
#include "obslam/core/pinhole_camera.h"
#include "obslam/core/text_table.h"
#include "obslam/core/triangulation.h"
#include "obslam/solver/imu_preintegration.h"

namespace obslam::internal {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The window's pixel rays (its epochs are WindowDeltas).
struct WindowRay {
  int track;
  int camera;
  std::size_t epoch;
  Eigen::Vector3d r_b, f_b;  // camera centre and unit ray, body frame of the epoch
  double sigma;              // angular noise [rad]
};

// A pixel's angular noise [rad]: the pixel noise over the focal length.
double AngularSigma(const DatasetConfig& c, const PinholeCamera& camera) {
  return c.camera.pixel_noise / std::sqrt(camera.intrinsics().fu * camera.intrinsics().fv);
}

constexpr double kMaxStereoSigmas = 4.0;
struct StereoPoint {
  int track;
  Eigen::Vector3d y_b;
  Eigen::Matrix3d covariance;
};

// The stereo points of one epoch's rays [begin, end) (header comment).
std::vector<StereoPoint> StereoPoints(std::vector<WindowRay>::const_iterator begin,
                                      std::vector<WindowRay>::const_iterator end) {
  std::map<int, std::vector<const WindowRay*>> by_track;
  for (auto ray = begin; ray != end; ++ray) by_track[ray->track].push_back(&*ray);
  std::vector<StereoPoint> points;
  for (const auto& [track, track_rays] : by_track) {
    std::vector<TriangulationRay> in_b;
    std::vector<double> sigma;
    std::set<int> cameras;
    for (const WindowRay* ray : track_rays) {
      if (!cameras.insert(ray->camera).second) continue;  // one ray per camera
      in_b.push_back({ray->r_b, ray->f_b});
      sigma.push_back(ray->sigma);
    }
    if (in_b.size() < 2) continue;
    const StatusOr<TriangulatedPoint> point = TriangulatePoint(in_b);
    // A pair whose rays miss each other by more than the noise allows is a
    // mismatch: left out.
    const double largest_sigma = *std::max_element(sigma.begin(), sigma.end());
    if (!point.ok() || point.value().max_angle_error_rad > kMaxStereoSigmas * largest_sigma) continue;
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < in_b.size(); ++i) {
      const Eigen::Vector3d d = point.value().m_n - in_b[i].o_n;
      const Eigen::Vector3d u = in_b[i].u_n.normalized();
      information += (Eigen::Matrix3d::Identity() - u * u.transpose()) / (d.squaredNorm() * sigma[i] * sigma[i]);
    }
    points.push_back({track, point.value().m_n, information.inverse()});
  }
  return points;
}

constexpr int kGaussNewtonIterations = 6;
constexpr int kMismatchRounds = 3;
constexpr double kSettledTiltRad = 1e-9;  // Gauss-Newton stops below this change of b's direction
constexpr double kHuberWhitened = 3.0;    // |e|_C beyond which a ray's weight falls as 1 / |e|_C

// The angular residual of a ray and its Jacobian, at the landmark m and the
// alignment ab (frame of r): the predicted ray u = d / |d|, d = y - r_b,
// y = dR^T (m - a T - b T^2/2 - dp), seen across the measured ray f,
//   e = P u,  de/dy = P (I - u u^T) / |d|,
// P the two unit rows across f. e is the angle to first order. The linear
// form of the same constraint, P (y - r_b) = 0 weighted by the range, holds
// the measured ray in its weights and is biased by its noise (measured at 1
// px with the true ranges: 12 sigma off in tilt; this, 1.4 sigma).
struct AngularResidual {
  Eigen::Vector2d e;
  Eigen::Matrix<double, 2, 3> B;  // de / d(m - a T - b T^2/2), frame of r
  Eigen::Vector3d y_b;            // the predicted landmark, body frame of the epoch
};
AngularResidual ResidualOf(const WindowRay& ray, const ImuDeltas& d, const Eigen::Vector3d& m,
                           const Eigen::Matrix<double, 6, 1>& ab) {
  AngularResidual r;
  r.y_b = d.R.transpose() * (m - ab.head<3>() * d.T - 0.5 * ab.tail<3>() * d.T * d.T - d.p);
  const Eigen::Vector3d to_m = r.y_b - ray.r_b;
  const Eigen::Vector3d u = to_m.normalized();
  const Eigen::Vector3d e1 = ray.f_b.unitOrthogonal(), e2 = ray.f_b.cross(e1);
  Eigen::Matrix<double, 2, 3> P;
  P << e1.transpose(), e2.transpose();
  r.e = P * u;
  r.B = P * (Eigen::Matrix3d::Identity() - u * u.transpose()) * d.R.transpose() / to_m.norm();
  return r;
}

// A ray's angular residual e at the iterate (m_r, at), its covariance C
// (the ray's angular noise and the epoch's deltas through J), and its
// linearised rows in Add's form: B (m - A theta - K db - s) = -e at
// s = c0 - B^+ e, c0 = m_r - A theta_0 - K db_0, weighted by C^-1, with
// K = ds/d(db) = J * bias_jacobian through the deltas. Requires the epoch's
// deltas integrated at the iterate's bias corrections (linearized_at =
// at.bias_correction = db_0).
struct RayRow {
  Eigen::Vector2d e;
  Eigen::Matrix2d C;
  Eigen::Matrix3d W;
  Eigen::Vector3d s;
  Eigen::Matrix<double, 3, 6> K;
};
RayRow RowOf(const WindowRay& ray, const WindowDeltas& epoch, const Eigen::Vector3d& m_r,
             const TiltVelocityAlignment& at) {
  DCHECK(epoch.linearized_at == at.bias_correction) << "the deltas are not at the iterate's biases";
  const ImuDeltas& d = epoch.deltas;
  const AngularResidual r = ResidualOf(ray, d, m_r, at.ab);
  const Eigen::Matrix<double, 3, 9> J = TiltVelocityLeastSquares::DeltasJacobian(d, r.y_b);
  const Eigen::Matrix<double, 2, 9> BJ = r.B * J;
  RayRow row;
  row.e = r.e;
  row.C = ray.sigma * ray.sigma * Eigen::Matrix2d::Identity() + BJ * epoch.covariance * BJ.transpose();
  row.K = J * epoch.bias_jacobian;
  const Eigen::Vector3d c0 =
      m_r - at.ab.head<3>() * d.T - 0.5 * at.ab.tail<3>() * d.T * d.T - row.K * at.bias_correction;
  const Eigen::Matrix<double, 3, 2> B_plus = r.B.transpose() * (r.B * r.B.transpose()).inverse();
  row.W = r.B.transpose() * row.C.inverse() * r.B;
  row.s = c0 - B_plus * r.e;
  return row;
}

// Gauss-Newton on the window's angular residuals (ResidualOf), whitened by
// the rays' angular noise and the epochs' deltas, from `start`, every track
// triangulated in the frame of r at each iterate (triangulation.h: parallax
// at least 1 degree, in front of every camera; the others do not enter that
// iteration), so that the landmarks follow the trajectory exactly, each ray
// with Huber's weight at kHuberWhitened (iteratively reweighted). After it
// converges, tracks whose sum e^T C^-1 e (RowOf) exceeds the 99.9% point of
// chi-square(2n - 3) over their n rays (mismatches) are left out and it runs
// again, up to kMismatchRounds times. `window` gets the tracks whose rays
// gave the solution, and how many of the others were left out as mismatches
// or did not triangulate at the iterate. With
// `bias_information`, the biases'
// corrections are unknowns too, with that prior information, and the deltas
// (`epochs`, at `times`, from step 1 at the initial biases) are integrated
// again at each iterate's (WindowDeltas' first order does not carry far
// enough).
std::optional<TiltVelocityAlignment> RefineOnBearings(const Dataset& dataset, TimeNs t_r,
                                                      const std::vector<TimeNs>& times,
                                                      std::vector<WindowDeltas> epochs,
                                                      const std::vector<WindowRay>& rays,
                                                      const TiltVelocityAlignment& start, const NavState& x_r,
                                                      const std::optional<Matrix6d>& bias_information,
                                                      PixelWindow* window) {
  const double gravity = dataset.config.gravity;
  std::map<int, std::vector<const WindowRay*>> by_track;
  for (const WindowRay& ray : rays) by_track[ray.track].push_back(&ray);
  // The deltas of every epoch at the iterate's bias corrections: integrated
  // again whenever they differ from those `epochs` were integrated at.
  const auto correct = [&](const TiltVelocityAlignment& at) {
    if (!epochs.empty() && epochs.front().linearized_at != at.bias_correction) {
      epochs = DeltasOver(dataset, t_r, times, at.bias_correction);
    }
  };
  // A track triangulated in the frame of r at the current solution.
  const auto triangulate = [&](const std::vector<const WindowRay*>& track_rays,
                               const TiltVelocityAlignment& at) -> std::optional<Eigen::Vector3d> {
    if (track_rays.size() < 2) return std::nullopt;
    std::vector<TriangulationRay> in_r;
    for (const WindowRay* ray : track_rays) {
      const ImuDeltas& d = epochs[ray->epoch].deltas;
      in_r.push_back({at.ab.head<3>() * d.T + 0.5 * at.ab.tail<3>() * d.T * d.T + d.R * ray->r_b + d.p,
                      d.R * ray->f_b});
    }
    const StatusOr<TriangulatedPoint> point = TriangulatePoint(in_r);
    return point.ok() ? std::optional(point.value().m_n) : std::nullopt;
  };
  std::optional<TiltVelocityAlignment> aligned = start;
  correct(*aligned);
  std::set<int> mismatched;
  std::set<int> fed;  // the tracks whose rays gave `aligned`
  for (int round = 0; round < kMismatchRounds && aligned; ++round) {
    for (int iteration = 0; iteration < kGaussNewtonIterations && aligned; ++iteration) {
      TiltVelocityLeastSquares gn;
      if (bias_information) gn.SetBiasPrior(*bias_information);
      std::set<int> feeding;
      for (const auto& [track, track_rays] : by_track) {
        if (mismatched.count(track) > 0) continue;
        const std::optional<Eigen::Vector3d> m_r = triangulate(track_rays, *aligned);
        if (!m_r) continue;
        feeding.insert(track);
        for (const WindowRay* ray : track_rays) {
          const RayRow row = RowOf(*ray, epochs[ray->epoch], *m_r, *aligned);
          // Huber's weight on the whitened residual, so that mismatches do
          // not carry the iterates away before the chi-square test sees them.
          const double whitened = std::sqrt(row.e.dot(row.C.ldlt().solve(row.e)));
          const double weight = whitened > kHuberWhitened ? kHuberWhitened / whitened : 1.0;
          gn.AddRows(track, epochs[ray->epoch].deltas.T, weight * row.W, row.s, row.K);
        }
      }
      const Eigen::Vector3d b_before = aligned->ab.tail<3>().normalized();
      aligned = gn.Solve(x_r, gravity);
      if (!aligned) break;
      fed = std::move(feeding);
      correct(*aligned);
      if ((aligned->ab.tail<3>().normalized() - b_before).norm() < kSettledTiltRad) break;
    }
    if (!aligned) break;
    bool more = false;
    for (const auto& [track, track_rays] : by_track) {
      if (mismatched.count(track) > 0) continue;
      const std::optional<Eigen::Vector3d> m_r = triangulate(track_rays, *aligned);
      if (!m_r) continue;
      double chi2 = 0.0;
      for (const WindowRay* ray : track_rays) {
        const RayRow row = RowOf(*ray, epochs[ray->epoch], *m_r, *aligned);
        chi2 += row.e.dot(row.C.ldlt().solve(row.e));
      }
      if (chi2 > ChiSquareQuantile(0.999, 2.0 * static_cast<double>(track_rays.size()) - 3.0)) {
        mismatched.insert(track);
        more = true;
      }
    }
    if (!more) break;
  }
  if (!aligned) return std::nullopt;
  for (const auto& [track, track_rays] : by_track) {
    if (fed.count(track) > 0) continue;
    ++(mismatched.count(track) > 0 ? window->mismatched_tracks : window->untriangulated_tracks);
  }
  window->start_tracks = std::move(fed);
  return aligned;
}

}  // namespace

std::optional<TiltVelocityAlignment> AlignWithPixelTracks(const Dataset& d, std::size_t first, const NavState& x_r,
                                                          TimeNs window_end, double target_tilt_sigma,
                                                          const std::optional<BiasPriorSpec>& bias_prior,
                                                          PixelWindow* window, std::string* why) {
  const std::vector<PixelObservation>& obs = d.pixel_observations;
  const TimeNs t_r = obs[first].t_ns;
  std::optional<Matrix6d> bias_information;
  if (bias_prior) {
    Eigen::Matrix<double, 6, 1> variances;
    variances << Eigen::Vector3d::Constant(bias_prior->accel_var), Eigen::Vector3d::Constant(bias_prior->gyro_var);
    bias_information = variances.cwiseInverse().asDiagonal();
  }
  TiltVelocityLeastSquares stereo;  // step 1, at the initial biases
  WindowIntegrator from_r(d, t_r);
  std::vector<TimeNs> times;  // of the window's epochs
  std::vector<WindowDeltas> epochs;
  std::vector<WindowRay> rays;
  // Step 1's solution of smallest tilt sigma so far, and its window.
  struct Best {
    TiltVelocityAlignment alignment;
    std::size_t epochs, rays;
    int used;
    TimeNs until;
  };
  std::optional<Best> best;
  int pixels = 0;
  for (std::size_t j = first; j < obs.size() && obs[j].t_ns <= window_end;) {
    const TimeNs t_k = obs[j].t_ns;
    const std::size_t begin = j;
    while (j < obs.size() && obs[j].t_ns == t_k) ++j;
    times.push_back(t_k);
    epochs.push_back(from_r.To(t_k));
    const WindowDeltas& w = epochs.back();
    const auto first_pixel = obs.begin() + static_cast<std::ptrdiff_t>(begin);
    const auto end_pixel = obs.begin() + static_cast<std::ptrdiff_t>(j);
    const std::size_t epoch_rays = rays.size();
    for (auto o = first_pixel; o != end_pixel; ++o) {
      const PinholeCamera& camera = d.config.camera.pinhole_cameras[static_cast<std::size_t>(o->camera)];
      Eigen::Vector3d ray_c;
      if (!camera.Unproject(o->uv, &ray_c)) continue;
      rays.push_back({o->track_id, o->camera, times.size() - 1, camera.r_b(), camera.C_bc() * ray_c,
                      AngularSigma(d.config, camera)});
    }
    for (const StereoPoint& p : StereoPoints(rays.cbegin() + static_cast<std::ptrdiff_t>(epoch_rays), rays.cend())) {
      stereo.Add(p.track, w.deltas, p.y_b, p.covariance, w.covariance);
    }
    pixels += static_cast<int>(j - begin);
    const std::optional<TiltVelocityAlignment> aligned = stereo.Solve(x_r, d.config.gravity);
    if (aligned && (!best || aligned->tilt_sigma < best->alignment.tilt_sigma)) {
      best = Best{*aligned, times.size(), rays.size(), pixels, t_k};
    }
    if (aligned && aligned->tilt_sigma <= target_tilt_sigma) break;
  }
  if (!best) {
    *why = "the " + std::to_string(pixels) + " pixels up to " + FormatG(ToSeconds(window_end - t_r), 3) +
           " s after the first epoch do not determine the gravity seen in the body (tracks triangulated by two "
           "cameras at fewer than three times, or |b| not within 20% of g)";
    return std::nullopt;
  }
  // The window of that solution: the first one to reach the target, or,
  // where none does (the deltas at the initial biases drift from the rays),
  // the best.
  window->pixels = best->used;
  window->until = best->until;
  times.resize(best->epochs);
  epochs.resize(best->epochs);
  rays.resize(best->rays);
  std::optional<TiltVelocityAlignment> refined =
      RefineOnBearings(d, t_r, times, std::move(epochs), rays, best->alignment, x_r, bias_information,
                       window);
  if (!refined) {
    *why = "the Gauss-Newton refinement on the " + std::to_string(best->used) +
           " pixels of the stereo alignment's window did not converge to a gravity within 20% of g";
  }
  return refined;
}

}  // namespace obslam::internal
