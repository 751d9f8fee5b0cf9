#include "inertial_alignment.h"

#include <cmath>
#include <map>
#include <set>

#include <Eigen/Dense>

#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"

namespace obslam::internal {

namespace {

// IMU deltas composed over keyframes [from, to).
struct Deltas {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double T = 0.0;
  void Append(const ImuPreintegration& pre, const ImuBiases& b) {
    p += v * pre.duration() + R * pre.CorrectedDeltaP(b);
    v += R * pre.CorrectedDeltaV(b);
    R = R * pre.CorrectedDeltaR(b);
    T += pre.duration();
  }
};

}  // namespace

bool AlignWithLandmarks(SmootherProblem* p, double window_s) {
  const auto& obs = p->body_observations();
  if (obs.empty()) return false;
  const int r = obs.front().keyframe;  // first keyframe with observations
  const TimeNs end = p->keyframe_time(r) + FromSeconds(window_s);
  std::map<int, const SmootherProblem::BodyObservation*> reference;  // landmark -> its observation at r
  for (const auto& o : obs) {
    if (o.keyframe == r) reference[o.landmark] = &o;
  }
  // Deltas from r to every keyframe in the window.
  std::vector<Deltas> deltas(1);
  for (int k = r; k + 1 < p->num_keyframes() && p->keyframe_time(k + 1) <= end; ++k) {
    Deltas d = deltas.back();
    d.Append(p->Preintegration(k), p->Biases(k));
    deltas.push_back(d);
  }
  // u = a T + b T^2 / 2 for every later observation of a reference landmark.
  Eigen::Matrix<double, 6, 6> AtA = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> Atu = Eigen::Matrix<double, 6, 1>::Zero();
  std::set<int> times;
  for (const auto& o : obs) {
    const int j = o.keyframe - r;
    if (j <= 0 || j >= static_cast<int>(deltas.size())) continue;
    const auto ref = reference.find(o.landmark);
    if (ref == reference.end()) continue;
    const Deltas& d = deltas[static_cast<std::size_t>(j)];
    const Eigen::Vector3d u = ref->second->y_b - d.R * o.y_b - d.p;
    Eigen::Matrix<double, 3, 6> A;
    A << d.T * Eigen::Matrix3d::Identity(), 0.5 * d.T * d.T * Eigen::Matrix3d::Identity();
    // Weighted by the observations' noise (range noise is large along y).
    const Eigen::Matrix3d W = (ref->second->covariance + d.R * o.covariance * d.R.transpose()).inverse();
    AtA += A.transpose() * W * A;
    Atu += A.transpose() * W * u;
    times.insert(j);
  }
  if (times.size() < 3) return false;
  const Eigen::Matrix<double, 6, 1> ab = AtA.ldlt().solve(Atu);
  const Eigen::Vector3d a = ab.head<3>(), b = ab.tail<3>();
  if (!(std::abs(b.norm() - p->gravity()) < 0.2 * p->gravity())) return false;

  // Smallest rotation taking the estimated gravity direction onto g_n.
  NavState x_r = p->State(r);
  const Eigen::Vector3d g_n = GravityNav(p->gravity());
  const Eigen::Vector3d d1 = (x_r.C_nb * b).normalized(), d2 = g_n.normalized();
  const Eigen::Vector3d axis = d1.cross(d2);
  const double angle = std::atan2(axis.norm(), d1.dot(d2));
  if (axis.norm() > 1e-12) x_r.C_nb = Exp(angle * axis.normalized()) * x_r.C_nb;
  x_r.v_n = x_r.C_nb * a;

  // Back to keyframe 0 through the IMU, keeping its position; then forward.
  NavState x0 = p->State(0);
  if (r == 0) {
    x0.C_nb = x_r.C_nb;
    x0.v_n = x_r.v_n;
  } else {
    Deltas d;
    for (int k = 0; k < r; ++k) d.Append(p->Preintegration(k), p->Biases(k));
    x0.C_nb = x_r.C_nb * d.R.transpose();
    x0.v_n = x_r.v_n - g_n * d.T - x0.C_nb * d.v;
  }
  const NavStateBlock block = ToBlock(x0);
  std::copy(block.begin(), block.end(), p->state_block(0));
  p->PredictFrom(0);
  return true;
}

}  // namespace obslam::internal
