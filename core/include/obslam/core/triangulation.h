#ifndef OBSLAM_CORE_TRIANGULATION_H_
#define OBSLAM_CORE_TRIANGULATION_H_

// Multi-view triangulation of one landmark m_n from N >= 2 bearing rays, each
// a camera centre o_n [m] and a direction u_n (unit after normalisation), both
// in the nav frame. A pixel uv seen by a PinholeCamera at the body pose
// (p_n, C_nb) gives o_n = p_n + C_nb r_b and u_n = C_nb C_bc ray_c with ray_c
// from PinholeCamera::Unproject(uv) (pinhole_camera.h).
//
// 1. Linear point (the midpoint method for N rays): with P_i = I - u_i u_i^T
//    the projector onto the plane normal to ray i,
//      x0 = argmin sum_i |P_i (x - o_i)|^2,  A x0 = sum_i P_i o_i,  A = sum_i P_i,
//    i.e. the point nearest to every ray in perpendicular distance. For two
//    skew rays it is the midpoint of their common perpendicular.
// 2. Gauss-Newton on the angular error: with d_i = x - o_i,
//      E(x) = sum_i |P_i d_i|^2 / |d_i|^2 = sum_i sin^2(angle(u_i, d_i)),
//    the sum of squared angles up to O(angle^4) (so, to that order, the
//    maximum-likelihood cost for independent isotropic angular noise on the
//    rays). Residual e_i = P_i d_i / |d_i|, Jacobian
//      de_i/dx = P_i (I - d_i d_i^T / |d_i|^2) / |d_i|.
//    A step is kept only if it lowers E and leaves every depth positive; the
//    iteration stops at the first step that is not kept, or after a step below
//    1e-12 of the mean distance from the centres.
//
// Report: the point; the parallax (largest angle between two rays of the set,
// below); the smallest depth u_i . (m_n - o_i) over the rays [m] (positive on
// success: the point is in front of every camera); the condition
// lambda_min(A) / N in [0, 2/3] (0 for parallel rays; two rays at angle t give
// sin^2(t/2)), a unitless degeneracy measure normalised by N; the largest
// angular residual at the point [rad]; and the Gauss-Newton steps kept.
//
// Parallax, exact for N <= kExactParallaxMaxRays (all pairs). For more rays
// O(N) by two sweeps: b = the ray farthest from ray 0, then the largest angle
// from b. That is the angle of a real pair, so at most the exact maximum, and
// by the triangle inequality on the sphere at least half of it; the minimum
// parallax test is therefore conservative (it may refuse a set whose exact
// parallax is up to twice the minimum, never accept one below it).
//
// Degeneracy. Two tests with the one threshold t_min (min_parallax_rad):
//   parallax >= t_min, and lambda_min(A) >= 1 - cos(t_min).
// Two rays at angle t give lambda_min(A) = 1 - |cos t|, so the second test is
// the first for lines instead of rays: it refuses rays that lie along nearly
// one line although their angle is near 180 deg (cameras facing each other
// across the point, depth along the line unobserved). For N rays A is at
// least the sum over the pair that realises the parallax, so the second test
// bites only when the parallax exceeds 180 deg - t_min. Under equal distances
// and angular noise sigma, lambda_min(A) / (d sigma)^2 is the information in
// the worst direction: the test asks for at least that of two rays at t_min.
// A pair's 1 - |cos t| is at most 1 (at 90 deg), so t_min is at most pi/2.
//
// Default minimum parallax, 1 degree: two rays with angular noise sigma and
// parallax t fix the depth d to about sigma_d / d = sqrt(2) sigma / t. For
// EuRoC's cameras (fu = 458 px) at 1 px, sigma = 2.2e-3 rad, so 1 degree
// gives a depth to about 18 %, a usable start for the bundle adjustment; the
// error grows as 1 / t (100 % at 0.18 deg), where a noisy pair can put the
// point behind the cameras. ORB-SLAM2 uses nearly the same bound (cos t <
// 0.9998, 1.15 deg, in LocalMapping::CreateNewMapPoints).
//
// Errors (a Status, never a crash), the message starting with the field:
//   "rays: ..."     fewer than 2 rays;
//   "ray K: ..."    a non-finite centre or direction, or a zero direction;
//   "options: ..."  a minimum parallax outside [1e-4, pi/2] rad (below 1e-4
//                   the eigenvalue test nears rounding) or negative iterations;
//   "parallax: ..." parallax below the minimum (rays nearly parallel), or rays
//                   along nearly one line (the eigenvalue test);
//   "depth: ..."    the point is behind camera K (depth <= 0).

#include <vector>

#include <Eigen/Core>

#include "obslam/core/status.h"

namespace obslam {

struct TriangulationRay {
  Eigen::Vector3d o_n = Eigen::Vector3d::Zero();  // camera centre, nav frame [m]
  Eigen::Vector3d u_n = Eigen::Vector3d::UnitZ();  // direction, nav frame; normalised here
};

struct TriangulationOptions {
  static constexpr double kDefaultMinParallaxRad = 3.14159265358979323846 / 180.0;  // 1 deg

  double min_parallax_rad = kDefaultMinParallaxRad;  // in [1e-4, pi/2]
  int max_gauss_newton_iterations = 10;              // 0: the linear point only
};

struct TriangulatedPoint {
  Eigen::Vector3d m_n = Eigen::Vector3d::Zero();  // landmark, nav frame [m]
  double parallax_rad = 0.0;                      // see the header comment
  double min_depth_m = 0.0;                       // min_i u_i . (m_n - o_i) > 0
  double condition = 0.0;                         // lambda_min(sum_i P_i) / N
  double max_angle_error_rad = 0.0;               // max_i angle(u_i, m_n - o_i)
  int gauss_newton_iterations = 0;                // steps kept
};

// Rays up to this count get the exact (all-pairs) parallax.
inline constexpr int kExactParallaxMaxRays = 64;

StatusOr<TriangulatedPoint> TriangulatePoint(const std::vector<TriangulationRay>& rays,
                                             const TriangulationOptions& options = {});

}  // namespace obslam

#endif  // OBSLAM_CORE_TRIANGULATION_H_
