#include "obslam/diagnostics/observability_over_time.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "obslam/core/ins_bias_error_model.h"
#include "obslam/core/ins_error_model.h"
#include "obslam/core/pwcs_model.h"
#include "obslam/core/text_table.h"
#include "obslam/diagnostics/time_varying_observability.h"

namespace obslam {

namespace {

// The information of whitened rows [H_x | H_m] over (x0, landmarks),
// landmarks kept as their blocks: I = [A B; B^T D], D block-diagonal; x0 of
// n = 9 or 15.
class GrowingInformation {
 public:
  GrowingInformation(int landmarks, const Eigen::VectorXd& prior_std, const OverTimeOptions& o)
      : B_(static_cast<std::size_t>(landmarks), Eigen::MatrixXd::Zero(prior_std.size(), 3)),
        D_(static_cast<std::size_t>(landmarks), Eigen::Matrix3d::Identity() / (o.prior_landmark_m * o.prior_landmark_m)) {
    A_ = prior_std.cwiseProduct(prior_std).cwiseInverse().asDiagonal();
    prior_ = A_;
  }
  // Whitened rows of landmark l: H_x (k x n) on x0, H_m (k x 3) on its position.
  void Add(int l, const Eigen::MatrixXd& H_x, const Eigen::MatrixXd& H_m) {
    const std::size_t i = static_cast<std::size_t>(l);
    A_ += H_x.transpose() * H_x;
    B_[i] += H_x.transpose() * H_m;
    D_[i] += H_m.transpose() * H_m;
  }
  // S = A - sum B_l D_l^-1 B_l^T: the information on x0 alone.
  Eigen::MatrixXd FirstStateInformation() const {
    Eigen::MatrixXd S = A_;
    for (std::size_t i = 0; i < B_.size(); ++i) S -= B_[i] * D_[i].ldlt().solve(B_[i].transpose());
    return S;
  }
  const Eigen::MatrixXd& prior() const { return prior_; }

 private:
  Eigen::MatrixXd A_, prior_;
  std::vector<Eigen::MatrixXd> B_;
  std::vector<Eigen::Matrix3d> D_;
};

// The prior standard deviations of x0 (options).
Eigen::VectorXd PriorStd(const OverTimeOptions& o) {
  Eigen::VectorXd p(o.biases ? kBiasedVehicleErrorDim : kVehicleErrorDim);
  p.head<9>() << Eigen::Vector3d::Constant(o.prior_position_m), Eigen::Vector3d::Constant(o.prior_velocity_mps),
      Eigen::Vector3d::Constant(o.prior_attitude_rad);
  if (o.biases) p.tail<6>() << Eigen::Vector3d::Constant(o.prior_accel_bias), Eigen::Vector3d::Constant(o.prior_gyro_bias);
  return p;
}

struct Direction {
  std::string name;
  std::string unit;
  Eigen::VectorXd c;  // unit combination of x0
  double prior = 0.0;  // its prior standard deviation; 0 for the modes
};

std::vector<Direction> FirstStateDirections(const OverTimeOptions& o) {
  const Eigen::VectorXd prior = PriorStd(o);
  const std::tuple<const char*, int, const char*> components[12] = {
      {"position_x", 0, "m"},         {"position_y", 1, "m"},         {"position_z", 2, "m"},
      {"roll", 6, "rad"},             {"pitch", 7, "rad"},            {"yaw", 8, "rad"},
      {"accel_bias_x", 9, "m/s^2"},   {"accel_bias_y", 10, "m/s^2"},  {"accel_bias_z", 11, "m/s^2"},
      {"gyro_bias_x", 12, "rad/s"},   {"gyro_bias_y", 13, "rad/s"},   {"gyro_bias_z", 14, "rad/s"}};
  std::vector<Direction> out;
  for (const auto& [name, i, unit] : components) {
    if (i >= prior.size()) break;
    out.push_back({name, unit, Eigen::VectorXd::Unit(prior.size(), i), prior[i]});
  }
  return out;
}

// Phi(t_k, t_0) over x0, for k visited in increasing order: the closed form
// of ins_error_model.h, or with biases the chain of
// BiasedErrorTransitionAlong between successive epochs (an IMU held between
// them: exact in (dp, dv, psi), the bias columns at the camera rate).
class TransitionFromStart {
 public:
  TransitionFromStart(const ObservedFlight& f, bool biases)
      : f_(f), biases_(biases), Phi_(Eigen::MatrixXd::Identity(biases ? kBiasedVehicleErrorDim : kVehicleErrorDim,
                                                               biases ? kBiasedVehicleErrorDim : kVehicleErrorDim)) {}
  const Eigen::MatrixXd& At(std::size_t k) {
    const StateEpoch& e = f_.epochs[k];
    const NavState& x0 = f_.first.state;
    if (!biases_) {
      Phi_ = ErrorTransitionAlong(x0.p_n, x0.v_n, e.state.p_n, e.state.v_n, ToSeconds(e.t_ns - f_.first.t_ns), f_.g_n);
      return Phi_;
    }
    for (; next_ <= k; ++next_) {
      const StateEpoch& from = next_ == 0 ? f_.first : f_.epochs[next_ - 1];
      const StateEpoch& to = f_.epochs[next_];
      const double dt = ToSeconds(to.t_ns - from.t_ns);
      if (dt > 0.0) Phi_ = BiasedErrorTransitionAlong(from.state, to.state, dt, f_.g_n) * Phi_;
    }
    return Phi_;
  }

 private:
  const ObservedFlight& f_;
  bool biases_;
  Eigen::MatrixXd Phi_;
  std::size_t next_ = 0;  // the next epoch the chain has not reached
};

enum class Geometry { kTrue, kFrozen };

// The rows of epoch k: H(r) Phi(t_k, t_0) with r from the true or the frozen
// geometry (the position at the start of the PWCS segment holding t_k),
// whitened by the relative-position noise; for a pixel, the bearing rows
// M [H(r) Phi | I] of the ray from its camera's centre (tom_rows.h), whitened
// by the bearing noise.
void AddEpoch(const ObservedFlight& f, std::size_t k, const Eigen::MatrixXd& Phi, Geometry geometry,
              const std::vector<std::size_t>& segment_of, const std::vector<Eigen::Vector3d>& segment_start_p,
              const OverTimeOptions& o, GrowingInformation* info) {
  const StateEpoch& e = f.epochs[k];
  const Eigen::Vector3d p = geometry == Geometry::kTrue ? e.state.p_n : segment_start_p[segment_of[k]];
  for (std::size_t i = 0; i < e.landmarks.size(); ++i) {
    const int l = e.landmarks[i];
    const Eigen::Vector3d r = f.landmarks_n[static_cast<std::size_t>(l)] - p;
    const Eigen::MatrixXd H_x = RelativePositionJacobianVehicle(r, o.sign) * Phi.topRows<9>();
    if (e.r_bc.empty()) {
      info->Add(l, H_x / o.noise, Eigen::Matrix3d::Identity() / o.noise);
    } else {
      const Eigen::Matrix<double, 2, 3> M = BearingProjection(r - e.state.C_nb * e.r_bc[i]) / o.bearing_noise_rad;
      info->Add(l, M * H_x, M);
    }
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
  GrowingInformation all(static_cast<int>(f.landmarks_n.size()), PriorStd(o), o);
  TransitionFromStart Phi(f, o.biases);
  for (std::size_t k = 0; k < f.epochs.size(); ++k) AddEpoch(f, k, Phi.At(k), Geometry::kTrue, {}, {}, o, &all);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(all.FirstStateInformation(), all.prior());
  std::vector<Direction> out;
  for (int i = 0; i < eig.eigenvalues().size() && out.size() < 2; ++i) {
    if (eig.eigenvalues()[i] < 2.0) continue;  // the rows add less than the prior's information
    out.push_back({"weakest_observable_" + std::to_string(out.size() + 1), "1", eig.eigenvectors().col(i).normalized()});
  }
  return out;
}

}  // namespace

OverTimeOptions OverTimeOptionsOf(const CameraSpec& camera, const std::optional<PriorSpec>& prior,
                                  const std::optional<double>& landmark_prior_var, bool biases,
                                  const std::optional<BiasPriorSpec>& bias_prior) {
  OverTimeOptions o;
  o.biases = biases;
  const BiasPriorSpec b = bias_prior.value_or(BiasPriorSpec{});
  o.prior_accel_bias = std::sqrt(b.accel_var);
  o.prior_gyro_bias = std::sqrt(b.gyro_var);
  const double noise = camera.model == CameraModel::kRelativePosition ? camera.position_noise : camera.range_noise;
  if (noise > 0.0) o.noise = noise;
  if (camera.model == CameraModel::kPinhole && camera.pixel_noise > 0.0 && !camera.pinhole_cameras.empty()) {
    double focal = 0.0;
    for (const PinholeCamera& c : camera.pinhole_cameras) focal += std::sqrt(c.intrinsics().fu * c.intrinsics().fv);
    o.bearing_noise_rad = camera.pixel_noise / (focal / static_cast<double>(camera.pinhole_cameras.size()));
  }
  if (prior) {
    o.prior_position_m = std::sqrt(prior->position_var);
    o.prior_velocity_mps = std::sqrt(prior->velocity_var);
    if (prior->attitude_var > 0.0) o.prior_attitude_rad = std::sqrt(prior->attitude_var);
  }
  if (landmark_prior_var) o.prior_landmark_m = std::sqrt(*landmark_prior_var);
  return o;
}

ObservabilityOverTime ComputeObservabilityOverTime(const ObservedFlight& f, const OverTimeOptions& o) {
  ObservabilityOverTime out;
  if (f.epochs.empty()) return out;
  std::vector<Direction> directions = FirstStateDirections(o);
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

  // The paper's frozen geometry is that of relative-position rows: bearings
  // get the time-varying analysis only.
  const bool bearings = f.bearing_only();
  std::vector<std::pair<const char*, Geometry>> analyses = {{"time_varying", Geometry::kTrue}};
  if (!bearings) analyses.push_back({"pwcs", Geometry::kFrozen});
  if (bearings) out.notes.push_back("pwcs: not applied (bearing rows; the paper's PWCS model has relative-position rows)");

  const std::vector<std::size_t> sampled = Thin(f.epochs.size(), o.max_points);
  for (const auto& [analysis, geometry] : analyses) {
    GrowingInformation info(static_cast<int>(f.landmarks_n.size()), PriorStd(o), o);
    TransitionFromStart Phi(f, o.biases);
    std::size_t s = 0;
    for (std::size_t k = 0; k < f.epochs.size(); ++k) {
      AddEpoch(f, k, Phi.At(k), geometry, segment_of, segment_start_p, o, &info);
      if (s >= sampled.size() || sampled[s] != k) continue;
      ++s;
      const Eigen::LDLT<Eigen::MatrixXd> S(info.FirstStateInformation());
      for (const Direction& d : directions) {
        const double var = d.c.dot(S.solve(d.c));
        out.rows.push_back({ToSeconds(f.epochs[k].t_ns - f.first.t_ns), analysis, d.name, std::sqrt(std::max(0.0, var)),
                            d.unit});
      }
    }
  }

  // When each first-state direction falls below half its prior.
  for (const Direction& d : directions) {
    if (d.prior <= 0.0) continue;
    for (const auto& analysis_geometry : analyses) {
      const std::string analysis = analysis_geometry.first;
      const auto below = std::find_if(out.rows.begin(), out.rows.end(), [&](const OverTimeRow& r) {
        return r.analysis == analysis && r.direction == d.name && r.std < 0.5 * d.prior;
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
