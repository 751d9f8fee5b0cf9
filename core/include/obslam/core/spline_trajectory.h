#ifndef OBSLAM_CORE_SPLINE_TRAJECTORY_H_
#define OBSLAM_CORE_SPLINE_TRAJECTORY_H_

// A C2 trajectory through recorded poses (a TUM file, EuRoC ground truth):
// uniform cubic B-splines on R^3 (position) and, cumulatively, on SO(3)
// (attitude), so that velocity, acceleration and angular rate are continuous
// and an IMU's readings can be derived from it.
//
// Knots u_i = t_0 + i D, D = the median pose interval; the poses are first
// resampled at the knots (linear in position, geodesic in attitude; the
// identity when the poses are already uniform). With s = (t - u_i)/D in [0, 1):
//   p(t) = sum_j B_j(s) c_{i-1+j},  B = ((1-s)^3, 3s^3 - 6s^2 + 4, -3s^3 + 3s^2 + 3s + 1, s^3) / 6
//   C(t) = R_{i-1} prod_{j=1..3} Exp(Bc_j(s) Log(R_{i+j-2}^T R_{i+j-1})),
//          Bc = ((5 + 3s - 3s^2 + s^3), (1 + 3s + 3s^2 - 2s^3), s^3) / 6  (cumulative basis)
// omega_b = (C^T dC/dt)^v = (A2 A3)^T w1 + A3^T w2 + w3, A_j = Exp(Bc_j Omega_j),
// w_j = dBc_j/dt Omega_j. The control points are solved so that the spline
// passes through every resampled pose: exactly for position (tridiagonal
// system, zero acceleration at both ends), by fixed-point correction to 1e-12 rad
// for attitude (zero angular acceleration increment at both ends).
// The trajectory covers [t_0, u_M], u_M the last knot not after the last pose.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/stamped_pose.h"
#include "obslam/core/status.h"
#include "obslam/core/trajectory.h"

namespace obslam {

class SplineTrajectory final : public Trajectory {
 public:
  // At least 4 poses with strictly increasing times.
  static StatusOr<SplineTrajectory> FromPoses(const std::vector<StampedPose>& poses,
                                              const Eigen::Vector3d& g_n);

  TimeNs start_ns() const override { return t0_ns_; }
  TimeNs end_ns() const override { return t0_ns_ + knot_ns_ * (num_knots_ - 1); }
  Eigen::Vector3d gravity_n() const override { return g_n_; }
  TrajectorySample Sample(TimeNs t) const override;

  TimeNs knot_interval_ns() const { return knot_ns_; }

 private:
  SplineTrajectory() = default;
  Eigen::Matrix3d Rotation(int i, double s, Eigen::Vector3d* omega_b) const;

  TimeNs t0_ns_ = 0;
  TimeNs knot_ns_ = 1;
  int num_knots_ = 0;                           // M + 1
  std::vector<Eigen::Vector3d> c_;              // position control points c_{-1..M+1}
  std::vector<Eigen::Matrix3d> R_;              // attitude control points R_{-1..M+1}
  std::vector<Eigen::Vector3d> Omega_;          // Log(R_{k-1}^T R_k), k = 0..M+1 (offset 1)
  Eigen::Vector3d g_n_ = Eigen::Vector3d::Zero();
};

}  // namespace obslam

#endif  // OBSLAM_CORE_SPLINE_TRAJECTORY_H_
