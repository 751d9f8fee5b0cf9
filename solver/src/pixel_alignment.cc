#include "pixel_alignment.h"

#include <cmath>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "obslam/core/chi_square.h"
#include "obslam/core/pinhole_camera.h"
#include "obslam/core/triangulation.h"
#include "obslam/solver/imu_preintegration.h"

namespace obslam::internal {

namespace {

constexpr double kMaxStereoSigmas = 4.0;
struct StereoPoint {
  int track;
  Eigen::Vector3d y_b;
  Eigen::Matrix3d covariance;
};
// A pixel's angular noise [rad]: the pixel noise over the focal length.
double AngularSigma(const DatasetConfig& c, const PinholeCamera& camera) {
  return c.camera.pixel_noise / std::sqrt(camera.intrinsics().fu * camera.intrinsics().fv);
}

std::vector<StereoPoint> StereoPoints(const DatasetConfig& c, std::vector<PixelObservation>::const_iterator begin,
                                      std::vector<PixelObservation>::const_iterator end) {
  std::map<int, std::vector<const PixelObservation*>> by_track;
  for (auto o = begin; o != end; ++o) by_track[o->track_id].push_back(&*o);
  std::vector<StereoPoint> points;
  for (const auto& [track, pixels] : by_track) {
    std::vector<TriangulationRay> rays;
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
    std::vector<double> sigma;
    std::set<int> cameras;
    for (const PixelObservation* o : pixels) {
      const PinholeCamera& camera = c.camera.pinhole_cameras[static_cast<std::size_t>(o->camera)];
      Eigen::Vector3d ray_c;
      if (!cameras.insert(o->camera).second || !camera.Unproject(o->uv, &ray_c)) continue;
      rays.push_back({camera.r_b(), camera.C_bc() * ray_c});
      sigma.push_back(AngularSigma(c, camera));
    }
    if (rays.size() < 2) continue;
    const StatusOr<TriangulatedPoint> point = TriangulatePoint(rays);
    // A pair whose rays miss each other by more than the noise allows is a
    // mismatch: left out.
    if (!point.ok() || point.value().max_angle_error_rad > kMaxStereoSigmas * sigma[0]) continue;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const Eigen::Vector3d d = point.value().m_n - rays[i].o_n;
      const Eigen::Vector3d u = rays[i].u_n.normalized();
      information += (Eigen::Matrix3d::Identity() - u * u.transpose()) / (d.squaredNorm() * sigma[i] * sigma[i]);
    }
    points.push_back({track, point.value().m_n, information.inverse()});
  }
  return points;
}

// The window's epochs and pixel rays, for the bearing least squares.
struct WindowEpoch {
  ImuDeltas deltas;
  Matrix9d covariance;
};
struct WindowRay {
  int track;
  std::size_t epoch;
  Eigen::Vector3d r_b, f_b;  // camera centre and unit ray, body frame of the epoch
  double sigma;              // angular noise [rad]
};

constexpr int kGaussNewtonIterations = 6;
constexpr int kMismatchRounds = 3;
constexpr double kSettledTiltRad = 1e-9;  // Gauss-Newton stops below this change of b's direction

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

// Gauss-Newton on the window's angular residuals (ResidualOf), whitened by
// the rays' angular noise and the epochs' deltas, from `start` and every
// track triangulated in the frame of r at it (triangulation.h: parallax at
// least 1 degree, in front of every camera; the others do not enter). After
// it converges, tracks whose sum (e / sigma)^2 exceeds the 99.9% point of
// chi-square(2n - 3) over their n rays (mismatches) are left out and it
// runs again, up to kMismatchRounds times.
std::optional<TiltVelocityAlignment> RefineOnBearings(const std::vector<WindowEpoch>& epochs,
                                                      const std::vector<WindowRay>& rays,
                                                      const TiltVelocityAlignment& start, const NavState& x_r,
                                                      double gravity) {
  std::map<int, std::vector<const WindowRay*>> by_track;
  for (const WindowRay& ray : rays) by_track[ray.track].push_back(&ray);
  std::map<int, Eigen::Vector3d> m;  // the tracks that enter
  for (const auto& [track, track_rays] : by_track) {
    if (track_rays.size() < 2) continue;
    std::vector<TriangulationRay> in_r;
    for (const WindowRay* ray : track_rays) {
      const ImuDeltas& d = epochs[ray->epoch].deltas;
      in_r.push_back({start.ab.head<3>() * d.T + 0.5 * start.ab.tail<3>() * d.T * d.T + d.R * ray->r_b + d.p,
                      d.R * ray->f_b});
    }
    if (const StatusOr<TriangulatedPoint> point = TriangulatePoint(in_r); point.ok()) m[track] = point.value().m_n;
  }
  std::optional<TiltVelocityAlignment> aligned = start;
  for (int round = 0; round < kMismatchRounds && aligned; ++round) {
    for (int iteration = 0; iteration < kGaussNewtonIterations && aligned; ++iteration) {
      TiltVelocityLeastSquares gn;
      for (const auto& [track, m_r] : m) {
        for (const WindowRay* ray : by_track[track]) {
          const WindowEpoch& epoch = epochs[ray->epoch];
          const ImuDeltas& d = epoch.deltas;
          const AngularResidual r = ResidualOf(*ray, d, m_r, aligned->ab);
          // The linearised rows B (m - A theta - s) = -e at s = c0 - B^+ e,
          // c0 = m_r - A theta_0, with the covariance of e.
          const Eigen::Matrix<double, 2, 9> BJ = r.B * TiltVelocityLeastSquares::DeltasJacobian(d, r.y_b);
          const Eigen::Matrix2d C =
              ray->sigma * ray->sigma * Eigen::Matrix2d::Identity() + BJ * epoch.covariance * BJ.transpose();
          const Eigen::Vector3d c0 = m_r - aligned->ab.head<3>() * d.T - 0.5 * aligned->ab.tail<3>() * d.T * d.T;
          const Eigen::Matrix<double, 3, 2> B_plus = r.B.transpose() * (r.B * r.B.transpose()).inverse();
          gn.AddRows(track, d.T, r.B.transpose() * C.inverse() * r.B, c0 - B_plus * r.e);
        }
      }
      const Eigen::Vector3d b_before = aligned->ab.tail<3>().normalized();
      aligned = gn.Solve(x_r, gravity);
      if (!aligned) break;
      for (auto it = m.begin(); it != m.end();) {
        const std::optional<Eigen::Vector3d> m_new = gn.Landmark(it->first, aligned->ab);
        if (m_new) {
          it->second = *m_new;
          ++it;
        } else {
          it = m.erase(it);
        }
      }
      if ((aligned->ab.tail<3>().normalized() - b_before).norm() < kSettledTiltRad) break;
    }
    if (!aligned) break;
    std::vector<int> mismatched;
    for (const auto& [track, m_r] : m) {
      double chi2 = 0.0;
      for (const WindowRay* ray : by_track[track]) {
        chi2 += ResidualOf(*ray, epochs[ray->epoch].deltas, m_r, aligned->ab).e.squaredNorm() /
                (ray->sigma * ray->sigma);
      }
      const double dof = 2.0 * static_cast<double>(by_track[track].size()) - 3.0;
      if (chi2 > ChiSquareQuantile(0.999, dof)) mismatched.push_back(track);
    }
    if (mismatched.empty()) break;
    for (int track : mismatched) m.erase(track);
  }
  return aligned;
}

}  // namespace

std::optional<TiltVelocityAlignment> AlignWithPixelTracks(const Dataset& d, std::size_t first, const NavState& x_r,
                                                          TimeNs window_end, double target_tilt_sigma, int* used,
                                                          TimeNs* used_until) {
  const std::vector<PixelObservation>& obs = d.pixel_observations;
  const TimeNs t_r = obs[first].t_ns;
  TiltVelocityLeastSquares stereo;
  std::vector<WindowEpoch> epochs;
  std::vector<WindowRay> rays;
  std::optional<TiltVelocityAlignment> aligned;
  *used = 0;
  *used_until = t_r;
  for (std::size_t j = first; j < obs.size() && obs[j].t_ns <= window_end;) {
    const TimeNs t_k = obs[j].t_ns;
    const std::size_t begin = j;
    while (j < obs.size() && obs[j].t_ns == t_k) ++j;
    const auto [deltas, deltas_covariance] = DeltasFrom(d, t_r, t_k);
    const auto first_pixel = obs.begin() + static_cast<std::ptrdiff_t>(begin);
    const auto end_pixel = obs.begin() + static_cast<std::ptrdiff_t>(j);
    for (const StereoPoint& p : StereoPoints(d.config, first_pixel, end_pixel)) {
      stereo.Add(p.track, deltas, p.y_b, p.covariance, deltas_covariance);
    }
    epochs.push_back({deltas, deltas_covariance});
    for (auto o = first_pixel; o != end_pixel; ++o) {
      const PinholeCamera& camera = d.config.camera.pinhole_cameras[static_cast<std::size_t>(o->camera)];
      Eigen::Vector3d ray_c;
      if (!camera.Unproject(o->uv, &ray_c)) continue;
      rays.push_back({o->track_id, epochs.size() - 1, camera.r_b(), camera.C_bc() * ray_c, AngularSigma(d.config, camera)});
    }
    *used += static_cast<int>(j - begin);
    *used_until = t_k;
    aligned = stereo.Solve(x_r, d.config.gravity);
    if (aligned && aligned->tilt_sigma <= target_tilt_sigma) break;
  }
  return aligned ? RefineOnBearings(epochs, rays, *aligned, x_r, d.config.gravity) : aligned;
}

}  // namespace obslam::internal
