#include "obslam/diagnostics/observability_over_time.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/pwcs_model.h"
#include "obslam/core/text_table.h"

namespace obslam {

namespace {

using Matrix93d = Eigen::Matrix<double, 9, 3>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

// The information of whitened rows over (x0, landmarks), landmarks kept as
// their blocks: I = [A B; B^T D], D block-diagonal.
class GrowingInformation {
 public:
  GrowingInformation(int landmarks, const OverTimeOptions& o)
      : B_(static_cast<std::size_t>(landmarks), Matrix93d::Zero()),
        D_(static_cast<std::size_t>(landmarks), Eigen::Matrix3d::Identity() / (o.prior_landmark_m * o.prior_landmark_m)),
        weight_(1.0 / (o.noise * o.noise)) {
    Vector9d prior;
    prior << Eigen::Vector3d::Constant(o.prior_position_m), Eigen::Vector3d::Constant(o.prior_velocity_mps),
        Eigen::Vector3d::Constant(o.prior_attitude_rad);
    A_ = prior.cwiseProduct(prior).cwiseInverse().asDiagonal();
    prior_ = A_;
  }
  // Rows [H | I] of landmark l.
  void Add(int l, const Matrix39d& H) {
    const std::size_t i = static_cast<std::size_t>(l);
    A_ += weight_ * H.transpose() * H;
    B_[i] += weight_ * H.transpose();
    D_[i] += weight_ * Eigen::Matrix3d::Identity();
  }
  // S = A - sum B_l D_l^-1 B_l^T: the information on x0 alone.
  Matrix9d FirstStateInformation() const {
    Matrix9d S = A_;
    for (std::size_t i = 0; i < B_.size(); ++i) S -= B_[i] * D_[i].inverse() * B_[i].transpose();
    return S;
  }
  const Matrix9d& prior() const { return prior_; }

 private:
  Matrix9d A_, prior_;
  std::vector<Matrix93d> B_;
  std::vector<Eigen::Matrix3d> D_;
  double weight_;
};

struct Direction {
  std::string name;
  std::string unit;
  Vector9d c;  // unit combination of x0
};

std::vector<Direction> FirstStateDirections() {
  const std::pair<const char*, int> components[6] = {{"position_x", 0}, {"position_y", 1}, {"position_z", 2},
                                                     {"roll", 6},       {"pitch", 7},      {"yaw", 8}};
  std::vector<Direction> out;
  for (const auto& [name, i] : components) out.push_back({name, i < 3 ? "m" : "rad", Vector9d::Unit(i)});
  return out;
}

enum class Geometry { kTrue, kFrozen };

// The rows of epoch k: H(r) Phi(t_k, t_0) with r from the true or the frozen
// geometry (the position at the start of the PWCS segment holding t_k).
void AddEpoch(const ObservedFlight& f, std::size_t k, Geometry geometry, const std::vector<std::size_t>& segment_of,
              const std::vector<Eigen::Vector3d>& segment_start_p, AttitudeSign sign, GrowingInformation* info) {
  const NavState& x0 = f.first.state;
  const StateEpoch& e = f.epochs[k];
  const Matrix9d Phi = ErrorTransitionAlong(x0.p_n, x0.v_n, e.state.p_n, e.state.v_n, ToSeconds(e.t_ns - f.first.t_ns), f.g_n);
  const Eigen::Vector3d p = geometry == Geometry::kTrue ? e.state.p_n : segment_start_p[segment_of[k]];
  for (int l : e.landmarks) {
    info->Add(l, RelativePositionJacobianVehicle(f.landmarks_n[static_cast<std::size_t>(l)] - p, sign) * Phi);
  }
}

// Every k-th of n indices so that at most max_points remain, and the last.
std::vector<std::size_t> Thin(std::size_t n, int max_points) {
  std::vector<std::size_t> keep;
  const std::size_t per = static_cast<std::size_t>(std::max(1, max_points));
  const std::size_t step = std::max<std::size_t>(1, (n + per - 1) / per);
  for (std::size_t i = step - 1; i < n; i += step) keep.push_back(i);
  if (keep.empty() || keep.back() != n - 1) keep.push_back(n - 1);
  return keep;
}

// The weakest observable modes of the whole flight's time-varying information.
std::vector<Direction> WeakestModes(const ObservedFlight& f, const OverTimeOptions& o) {
  GrowingInformation all(static_cast<int>(f.landmarks_n.size()), o);
  for (std::size_t k = 0; k < f.epochs.size(); ++k) AddEpoch(f, k, Geometry::kTrue, {}, {}, o.sign, &all);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix9d> eig(all.FirstStateInformation(), all.prior());
  std::vector<Direction> out;
  for (int i = 0; i < 9 && out.size() < 2; ++i) {
    if (eig.eigenvalues()[i] < 2.0) continue;  // the rows add less than the prior's information
    out.push_back({"weakest_observable_" + std::to_string(out.size() + 1), "1", eig.eigenvectors().col(i).normalized()});
  }
  return out;
}

}  // namespace

ObservabilityOverTime ComputeObservabilityOverTime(const ObservedFlight& f, const OverTimeOptions& o) {
  ObservabilityOverTime out;
  if (f.epochs.empty()) return out;
  std::vector<Direction> directions = FirstStateDirections();
  for (Direction& d : WeakestModes(f, o)) directions.push_back(std::move(d));

  // The PWCS segment of each epoch and the segment start positions.
  std::vector<std::size_t> segment_of(f.epochs.size(), 0);
  std::vector<Eigen::Vector3d> segment_start_p = {f.first.state.p_n};
  std::size_t next_boundary = 0;
  for (std::size_t k = 0; k < f.epochs.size(); ++k) {
    while (next_boundary < f.segment_boundaries.size() && f.epochs[k].t_ns >= f.segment_boundaries[next_boundary]) {
      segment_start_p.push_back(f.epochs[k].state.p_n);
      ++next_boundary;
    }
    segment_of[k] = segment_start_p.size() - 1;
  }

  const std::vector<std::size_t> sampled = Thin(f.epochs.size(), o.max_points);
  for (const auto& [analysis, geometry] :
       {std::pair<const char*, Geometry>{"time_varying", Geometry::kTrue}, {"pwcs", Geometry::kFrozen}}) {
    GrowingInformation info(static_cast<int>(f.landmarks_n.size()), o);
    std::size_t s = 0;
    for (std::size_t k = 0; k < f.epochs.size(); ++k) {
      AddEpoch(f, k, geometry, segment_of, segment_start_p, o.sign, &info);
      if (s >= sampled.size() || sampled[s] != k) continue;
      ++s;
      const Eigen::LDLT<Matrix9d> S(info.FirstStateInformation());
      for (const Direction& d : directions) {
        const double var = d.c.dot(S.solve(d.c));
        out.rows.push_back({ToSeconds(f.epochs[k].t_ns - f.first.t_ns), analysis, d.name, std::sqrt(std::max(0.0, var)),
                            d.unit});
      }
    }
  }

  // When each first-state direction falls below half its prior.
  for (const Direction& d : directions) {
    if (d.unit == "1") continue;
    const double prior = d.unit == "m" ? o.prior_position_m : o.prior_attitude_rad;
    for (const char* analysis : {"time_varying", "pwcs"}) {
      const auto below = std::find_if(out.rows.begin(), out.rows.end(), [&](const OverTimeRow& r) {
        return r.analysis == analysis && r.direction == d.name && r.std < 0.5 * prior;
      });
      out.notes.push_back(d.name + " (" + analysis + "): " +
                          (below == out.rows.end() ? std::string("never below half its prior (unobservable)")
                                                   : "below half its prior from t = " + FormatF(below->t_s, 1) + " s"));
    }
  }
  return out;
}

std::string OverTimeCsv(const ObservabilityOverTime& over_time) {
  std::ostringstream s;
  s.precision(10);
  s << "#t [s],analysis,direction,std,unit\n";
  for (const OverTimeRow& r : over_time.rows) {
    s << r.t_s << "," << r.analysis << "," << r.direction << "," << r.std << "," << r.unit << "\n";
  }
  return s.str();
}

}  // namespace obslam
