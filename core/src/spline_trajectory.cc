#include "obslam/core/spline_trajectory.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

#include "obslam/core/so3.h"

namespace obslam {

namespace {

constexpr int kMaxCorrections = 200;
constexpr double kAttitudeTolerance = 1e-12;  // [rad]

// Poses at t0 + i D, i = 0..M, interpolated between the recorded ones.
void Resample(const std::vector<StampedPose>& poses, TimeNs t0, TimeNs D, int num_knots,
              std::vector<Eigen::Vector3d>* p, std::vector<Eigen::Matrix3d>* R) {
  std::size_t k = 0;
  for (int i = 0; i < num_knots; ++i) {
    const TimeNs t = t0 + D * i;
    while (k + 2 < poses.size() && poses[k + 1].t_ns <= t) ++k;
    const StampedPose& a = poses[k];
    const StampedPose& b = poses[k + 1];
    const double w = std::clamp(static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns),
                                0.0, 1.0);
    p->push_back((1.0 - w) * a.p_n + w * b.p_n);
    const Eigen::Matrix3d Ra = a.q_nb.toRotationMatrix();
    R->push_back(Ra * Exp(w * Log(Ra.transpose() * b.q_nb.toRotationMatrix())));
  }
}

// c_{-1..M+1} with (c_{i-1} + 4 c_i + c_{i+1}) / 6 = P_i and zero second
// derivative at both ends (c_{-1} = 2 c_0 - c_1, so c_0 = P_0; same at M).
std::vector<Eigen::Vector3d> InterpolatingControlPoints(const std::vector<Eigen::Vector3d>& P) {
  const int M = static_cast<int>(P.size()) - 1;
  std::vector<Eigen::Vector3d> c(static_cast<std::size_t>(M + 1));
  c[0] = P[0];
  c[static_cast<std::size_t>(M)] = P[static_cast<std::size_t>(M)];
  // Thomas algorithm for c_1..c_{M-1}: c_{i-1} + 4 c_i + c_{i+1} = 6 P_i.
  const int n = M - 1;
  if (n > 0) {
    std::vector<double> cp(static_cast<std::size_t>(n));
    std::vector<Eigen::Vector3d> d(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d rhs = 6.0 * P[static_cast<std::size_t>(i + 1)];
      if (i == 0) rhs -= c[0];
      if (i == n - 1) rhs -= c[static_cast<std::size_t>(M)];
      const double denom = 4.0 - (i > 0 ? cp[static_cast<std::size_t>(i - 1)] : 0.0);
      cp[static_cast<std::size_t>(i)] = 1.0 / denom;
      d[static_cast<std::size_t>(i)] =
          (rhs - (i > 0 ? d[static_cast<std::size_t>(i - 1)] : Eigen::Vector3d::Zero())) / denom;
    }
    c[static_cast<std::size_t>(n)] = d[static_cast<std::size_t>(n - 1)];
    for (int i = n - 2; i >= 0; --i) {
      c[static_cast<std::size_t>(i + 1)] =
          d[static_cast<std::size_t>(i)] - cp[static_cast<std::size_t>(i)] * c[static_cast<std::size_t>(i + 2)];
    }
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(M + 3));
  out.push_back(2.0 * c[0] - c[1]);
  out.insert(out.end(), c.begin(), c.end());
  out.push_back(2.0 * c[static_cast<std::size_t>(M)] - c[static_cast<std::size_t>(M - 1)]);
  return out;
}

}  // namespace

StatusOr<SplineTrajectory> SplineTrajectory::FromPoses(const std::vector<StampedPose>& poses,
                                                       const Eigen::Vector3d& g_n) {
  if (poses.size() < 4) return Status::Error("a spline trajectory needs at least 4 poses");
  std::vector<TimeNs> intervals;
  for (std::size_t k = 1; k < poses.size(); ++k) {
    if (poses[k].t_ns <= poses[k - 1].t_ns) {
      return Status::Error("pose times must increase strictly (pose " + std::to_string(k) + ")");
    }
    intervals.push_back(poses[k].t_ns - poses[k - 1].t_ns);
  }
  std::nth_element(intervals.begin(), intervals.begin() + static_cast<long>(intervals.size() / 2),
                   intervals.end());
  SplineTrajectory s;
  s.g_n_ = g_n;
  s.t0_ns_ = poses.front().t_ns;
  s.knot_ns_ = intervals[intervals.size() / 2];
  s.num_knots_ = static_cast<int>((poses.back().t_ns - s.t0_ns_) / s.knot_ns_) + 1;
  if (s.num_knots_ < 4) return Status::Error("a spline trajectory needs at least 4 knots");

  std::vector<Eigen::Vector3d> P;
  std::vector<Eigen::Matrix3d> Q;
  Resample(poses, s.t0_ns_, s.knot_ns_, s.num_knots_, &P, &Q);
  s.c_ = InterpolatingControlPoints(P);

  // Attitude: start from the poses, then correct each control rotation by
  // 3/2 of the error at its knot (the knot value weighs R_i by 4/6, so the
  // linearised iteration contracts by 1/2 per step).
  const int M = s.num_knots_ - 1;
  s.R_.resize(static_cast<std::size_t>(M + 3));
  for (int i = 0; i <= M; ++i) s.R_[static_cast<std::size_t>(i + 1)] = Q[static_cast<std::size_t>(i)];
  const auto set_ends = [&s, M] {
    const Eigen::Matrix3d& R0 = s.R_[1];
    const Eigen::Matrix3d& R1 = s.R_[2];
    s.R_[0] = R0 * Exp(-Log(R0.transpose() * R1));
    const Eigen::Matrix3d& RM = s.R_[static_cast<std::size_t>(M + 1)];
    const Eigen::Matrix3d& RM1 = s.R_[static_cast<std::size_t>(M)];
    s.R_[static_cast<std::size_t>(M + 2)] = RM * Exp(Log(RM1.transpose() * RM));
    s.Omega_.resize(s.R_.size());
    s.Omega_[0].setZero();
    for (std::size_t k = 1; k < s.R_.size(); ++k) s.Omega_[k] = Log(s.R_[k - 1].transpose() * s.R_[k]);
  };
  set_ends();
  for (int iteration = 0; iteration < kMaxCorrections; ++iteration) {
    double worst = 0.0;
    std::vector<Eigen::Vector3d> error(static_cast<std::size_t>(M + 1));
    for (int i = 0; i <= M; ++i) {
      const Eigen::Matrix3d E = i < M ? s.Rotation(i, 0.0, nullptr) : s.Rotation(M - 1, 1.0, nullptr);
      error[static_cast<std::size_t>(i)] = Log(E.transpose() * Q[static_cast<std::size_t>(i)]);
      worst = std::max(worst, error[static_cast<std::size_t>(i)].norm());
    }
    if (worst < kAttitudeTolerance) break;
    for (int i = 0; i <= M; ++i) {
      Eigen::Matrix3d& Ri = s.R_[static_cast<std::size_t>(i + 1)];
      Ri = Orthonormalize(Ri * Exp(1.5 * error[static_cast<std::size_t>(i)]));
    }
    set_ends();
  }
  return s;
}

Eigen::Matrix3d SplineTrajectory::Rotation(int i, double s, Eigen::Vector3d* omega_b) const {
  // Control rotations R_{i-1}..R_{i+2} sit at R_[i]..R_[i+3]; Omega_j at Omega_[i+j].
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double b[3] = {(5.0 + 3.0 * s - 3.0 * s2 + s3) / 6.0, (1.0 + 3.0 * s + 3.0 * s2 - 2.0 * s3) / 6.0,
                       s3 / 6.0};
  Eigen::Matrix3d A[3];
  for (int j = 0; j < 3; ++j) A[j] = Exp(b[j] * Omega_[static_cast<std::size_t>(i + j + 1)]);
  if (omega_b != nullptr) {
    const double inv_dt = 1.0 / ToSeconds(knot_ns_);
    const double db[3] = {(3.0 - 6.0 * s + 3.0 * s2) / 6.0 * inv_dt, (3.0 + 6.0 * s - 6.0 * s2) / 6.0 * inv_dt,
                          3.0 * s2 / 6.0 * inv_dt};
    Eigen::Vector3d w[3];
    for (int j = 0; j < 3; ++j) w[j] = db[j] * Omega_[static_cast<std::size_t>(i + j + 1)];
    *omega_b = (A[1] * A[2]).transpose() * w[0] + A[2].transpose() * w[1] + w[2];
  }
  return R_[static_cast<std::size_t>(i)] * A[0] * A[1] * A[2];
}

TrajectorySample SplineTrajectory::Sample(TimeNs t) const {
  CHECK(t >= start_ns() && t <= end_ns()) << "time " << t << " ns outside the spline trajectory";
  int i = static_cast<int>((t - t0_ns_) / knot_ns_);
  i = std::min(i, num_knots_ - 2);
  const double dt = ToSeconds(knot_ns_);
  const double s = static_cast<double>(t - t0_ns_ - knot_ns_ * i) / static_cast<double>(knot_ns_);
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double B[4] = {(1 - s) * (1 - s) * (1 - s) / 6.0, (3 * s3 - 6 * s2 + 4) / 6.0,
                       (-3 * s3 + 3 * s2 + 3 * s + 1) / 6.0, s3 / 6.0};
  const double dB[4] = {-(1 - s) * (1 - s) / 2.0, (9 * s2 - 12 * s) / 6.0, (-9 * s2 + 6 * s + 3) / 6.0,
                        s2 / 2.0};
  const double ddB[4] = {(1 - s), (18 * s - 12) / 6.0, (-18 * s + 6) / 6.0, s};
  TrajectorySample out;
  out.state.p_n.setZero();
  out.state.v_n.setZero();
  out.a_n.setZero();
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d& c = c_[static_cast<std::size_t>(i + j)];  // c_{i-1+j}
    out.state.p_n += B[j] * c;
    out.state.v_n += dB[j] / dt * c;
    out.a_n += ddB[j] / (dt * dt) * c;
  }
  out.f_n = out.a_n - g_n_;
  out.state.C_nb = Rotation(i, s, &out.omega_b);
  return out;
}

}  // namespace obslam
