#include "obslam/core/trajectory_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include <Eigen/Geometry>
#include <glog/logging.h>

#include "obslam/core/so3.h"
#include "obslam/core/units.h"

namespace obslam {

GroundTruth::GroundTruth(std::vector<GroundTruthState> states, bool has_biases)
    : states_(std::move(states)), has_biases_(has_biases) {
  CHECK_GE(states_.size(), 2u) << "ground truth needs at least 2 samples";
}

StatusOr<GroundTruth> GroundTruth::FromDataset(const Dataset& d) {
  if (d.groundtruth_states && d.groundtruth_states->size() >= 2) return GroundTruth(*d.groundtruth_states, true);
  if (!d.groundtruth || d.groundtruth->size() < 2) {
    return Status::Error("dataset has no ground truth (groundtruth.csv or groundtruth.tum)");
  }
  const std::vector<StampedPose>& poses = *d.groundtruth;
  std::vector<GroundTruthState> states;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1;
    const std::size_t b = std::min(k + 1, poses.size() - 1);
    GroundTruthState s;
    s.t_ns = poses[k].t_ns;
    s.p_n = poses[k].p_n;
    s.q_nb = poses[k].q_nb;
    s.v_n = (poses[b].p_n - poses[a].p_n) / ToSeconds(poses[b].t_ns - poses[a].t_ns);
    states.push_back(s);
  }
  return GroundTruth(std::move(states), false);
}

GroundTruth::Bracket GroundTruth::BracketOf(TimeNs t) const {
  const auto it = std::upper_bound(states_.begin(), states_.end(), t,
                                   [](TimeNs x, const GroundTruthState& s) { return x < s.t_ns; });
  const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - states_.begin()), states_.size() - 1);
  const std::size_t i = j == 0 ? 0 : j - 1;
  const GroundTruthState& a = states_[i];
  const GroundTruthState& b = states_[j];
  const double w = b.t_ns == a.t_ns ? 0.0 : static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return {a, b, w};
}

NavState GroundTruth::At(TimeNs t) const {
  CHECK(Covers(t)) << "time " << t << " ns outside the ground truth";
  const auto [a, b, w] = BracketOf(t);
  NavState x;
  x.p_n = (1.0 - w) * a.p_n + w * b.p_n;
  x.v_n = (1.0 - w) * a.v_n + w * b.v_n;
  const Eigen::Matrix3d Ca = a.q_nb.toRotationMatrix();
  x.C_nb = Ca * Exp(w * Log(Ca.transpose() * b.q_nb.toRotationMatrix()));
  return x;
}

ImuBiases GroundTruth::BiasesAt(TimeNs t) const {
  CHECK(Covers(t)) << "time " << t << " ns outside the ground truth";
  const auto [a, b, w] = BracketOf(t);
  ImuBiases x;
  x.accel = (1.0 - w) * a.biases.accel + w * b.biases.accel;
  x.gyro = (1.0 - w) * a.biases.gyro + w * b.biases.gyro;
  return x;
}

YawTranslation AlignPositionAndYaw(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  CHECK_EQ(a.size(), b.size());
  YawTranslation out;
  if (a.empty()) return out;
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= static_cast<double>(a.size());
  mb /= static_cast<double>(b.size());
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d x = a[i] - ma, y = b[i] - mb;
    s += x.x() * y.y() - x.y() * y.x();
    c += x.x() * y.x() + x.y() * y.y();
  }
  out.yaw_rad = (s == 0.0 && c == 0.0) ? 0.0 : std::atan2(s, c);
  out.t_n = mb - out.R() * ma;
  return out;
}

Eigen::Matrix<double, 9, 1> NavErrorState(const NavState& truth, const NavState& estimate) {
  Eigen::Matrix<double, 9, 1> e;
  e << truth.p_n - estimate.p_n, truth.v_n - estimate.v_n, -Log(truth.C_nb * estimate.C_nb.transpose());
  return e;
}

TrajectoryRmse ComputeRmse(const std::vector<TimeNs>& times, const std::vector<NavState>& estimate,
                           const GroundTruth& truth, bool align) {
  CHECK_EQ(times.size(), estimate.size());
  std::vector<NavState> est, tru;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!truth.Covers(times[k])) continue;
    est.push_back(estimate[k]);
    tru.push_back(truth.At(times[k]));
  }
  TrajectoryRmse r;
  r.samples = static_cast<int>(est.size());
  if (est.empty()) {  // no error to average: not 0
    r.position_m = r.velocity_mps = r.attitude_deg = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  if (align) {
    std::vector<Eigen::Vector3d> a, b;
    for (std::size_t k = 0; k < est.size(); ++k) {
      a.push_back(est[k].p_n);
      b.push_back(tru[k].p_n);
    }
    r.alignment = AlignPositionAndYaw(a, b);
    for (NavState& x : est) x = r.alignment->Apply(x);
  }
  double sp = 0.0, sv = 0.0, sa = 0.0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    sp += (est[k].p_n - tru[k].p_n).squaredNorm();
    sv += (est[k].v_n - tru[k].v_n).squaredNorm();
    sa += std::pow(Log(est[k].C_nb.transpose() * tru[k].C_nb).norm() * kRadToDeg, 2);
  }
  const double n = static_cast<double>(est.size());
  r.position_m = std::sqrt(sp / n);
  r.velocity_mps = std::sqrt(sv / n);
  r.attitude_deg = std::sqrt(sa / n);
  return r;
}

RmseEvaluation EvaluateRmse(const std::vector<TimeNs>& times, const std::vector<NavState>& estimate,
                            const GroundTruth& truth, bool align) {
  RmseEvaluation out;
  if (times.empty()) return out;
  const TrajectoryRmse r = ComputeRmse(times, estimate, truth, align);
  char span[160];
  std::snprintf(span, sizeof(span), "the ground truth covers %.3f-%.3f s, the estimate %.3f-%.3f s",
                ToSeconds(truth.start_ns()), ToSeconds(truth.end_ns()), ToSeconds(times.front()),
                ToSeconds(times.back()));
  if (r.samples == 0) {
    out.note = std::string("no RMSE: no time of the estimate is covered by the ground truth (") + span + ")";
    return out;
  }
  if (r.samples < static_cast<int>(times.size())) {
    out.note = "RMSE over " + std::to_string(r.samples) + " of " + std::to_string(times.size()) +
               " estimate times: " + span;
  }
  out.rmse = r;
  return out;
}

std::optional<double> LandmarkRmse(const std::vector<LandmarkSpec>& estimate, const std::vector<LandmarkSpec>& truth,
                                   const std::optional<YawTranslation>& alignment) {
  std::map<int, Eigen::Vector3d> true_position;
  for (const LandmarkSpec& lm : truth) true_position[lm.id] = lm.m_n;
  double sum = 0.0;
  int n = 0;
  for (const LandmarkSpec& lm : estimate) {
    const auto it = true_position.find(lm.id);
    if (lm.known || it == true_position.end()) continue;
    const Eigen::Vector3d m = alignment ? alignment->Apply(lm.m_n) : lm.m_n;
    sum += (m - it->second).squaredNorm();
    ++n;
  }
  if (n == 0) return std::nullopt;
  return std::sqrt(sum / n);
}

TruthEvaluation EvaluateAgainstTruth(const Dataset& dataset, const TrajectoryEstimate& estimate, bool align) {
  TruthEvaluation e;
  const StatusOr<GroundTruth> truth = GroundTruth::FromDataset(dataset);
  if (!truth.ok() || estimate.t_ns.empty()) return e;
  RmseEvaluation rmse = EvaluateRmse(estimate.t_ns, estimate.states, truth.value(), align);
  e.rmse = rmse.rmse;
  e.note = std::move(rmse.note);
  if (e.rmse && dataset.landmarks) e.landmark_rmse_m = LandmarkRmse(estimate.landmarks, *dataset.landmarks, e.rmse->alignment);
  const TimeNs last = estimate.t_ns.back();
  if (!estimate.biases.empty() && truth.value().has_biases() && truth.value().Covers(last)) {
    e.true_final_biases = truth.value().BiasesAt(last);
  }
  return e;
}

}  // namespace obslam
