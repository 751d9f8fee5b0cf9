#include "obslam/evaluation/paper_reproduction.h"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "obslam/core/file_io.h"
#include "obslam/core/so3.h"
#include "obslam/core/strapdown_ins.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/report/estimator_summary.h"
#include "obslam/report/truth_evaluation.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/marginal_covariance.h"
#include "obslam/solver/refine.h"

namespace obslam::evaluation {

namespace {

// The covariances involving the two features at one epoch; absent before a
// feature enters the estimate.
struct FeatureBlocks {
  std::optional<Eigen::Matrix3d> m1, m2;
  std::optional<Eigen::Matrix3d> p_m2;   // Cov(p, m_2)
  std::optional<Eigen::Matrix3d> m1_m2;  // Cov(m_1, m_2)
};

Eigen::Vector3d StdOf(const Eigen::Matrix3d& P) { return P.diagonal().cwiseMax(0.0).cwiseSqrt(); }

EpochUncertainty Uncertainty(const NavState& x, const Eigen::Matrix<double, 9, 9>& P, const FeatureBlocks& f) {
  EpochUncertainty u;
  u.vehicle_std.head<6>() = P.diagonal().head<6>().cwiseMax(0.0).cwiseSqrt();
  const Eigen::Matrix3d M = RpyJacobianOfNavRotation(RpyFromRotation(x.C_nb));
  u.vehicle_std.tail<3>() = StdOf(M * P.block<3, 3>(6, 6) * M.transpose());
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  u.feature1_std = f.m1 ? StdOf(*f.m1) : nan;
  u.feature2_std = f.m2 ? StdOf(*f.m2) : nan;
  u.feature2_relative_std =
      f.m2 && f.p_m2 ? StdOf(*f.m2 + P.block<3, 3>(0, 0) - *f.p_m2 - f.p_m2->transpose()) : nan;
  u.baseline_std = f.m1 && f.m2 && f.m1_m2 ? StdOf(*f.m1 + *f.m2 - *f.m1_m2 - f.m1_m2->transpose()) : nan;
  return u;
}

StatusOr<EstimatorSeries> RunFilter(const Dataset& dataset, const EkfOptions& options,
                                    const PaperReproductionOptions& o, const std::string& name) {
  EstimatorSeries series;
  series.name = name;
  const auto observe = [&](const ErrorStateEkf& ekf) {
    const Eigen::MatrixXd& P = ekf.covariance();
    const int s1 = ekf.SlotOf(o.feature1_id), s2 = ekf.SlotOf(o.feature2_id);
    const Eigen::Index o1 = ekf.LandmarkOffset(s1), o2 = ekf.LandmarkOffset(s2);
    FeatureBlocks f;
    if (s1 >= 0) f.m1 = P.block<3, 3>(o1, o1);
    if (s2 >= 0) {
      f.m2 = P.block<3, 3>(o2, o2);
      f.p_m2 = P.block<3, 3>(0, o2);
    }
    if (s1 >= 0 && s2 >= 0) f.m1_m2 = P.block<3, 3>(o1, o2);
    series.uncertainty.push_back(Uncertainty(ekf.state(), P.topLeftCorner<9, 9>(), f));
  };
  StatusOr<EkfResult> r = RunEkf(dataset, options, observe);
  if (!r.ok()) return r.status();
  series.t_ns = r.value().estimate.t_ns;
  series.states = r.value().estimate.states;
  series.summary = EkfSummaryJson(r.value(), EvaluateAgainstTruth(dataset, r.value()));
  return series;
}

StatusOr<EstimatorSeries> RunBatch(const Dataset& dataset, const PaperReproductionOptions& o) {
  RefineOptions options;
  options.smoother.progress = false;
  options.smoother.num_threads = o.num_threads;
  options.covariance = false;
  StatusOr<RefineResult> refined = Refine(dataset, options);
  if (!refined.ok()) return refined.status();
  RefineResult& r = refined.value();
  if (!r.solve.converged) return Status::Error("batch smoother did not converge: " + r.solve.termination);
  SmootherProblem& p = *r.problem;
  int s1 = -1, s2 = -1;
  for (int l = 0; l < p.num_landmarks(); ++l) {
    if (p.landmark_id(l) == o.feature1_id) s1 = l;
    if (p.landmark_id(l) == o.feature2_id) s2 = l;
  }
  CrossCovarianceOptions cross;
  if (s1 >= 0) cross.cross_landmarks.push_back(s1);
  if (s2 >= 0) cross.cross_landmarks.push_back(s2);
  StatusOr<MarginalCovariances> cov = ComputeMarginalCovariances(&p, o.num_threads, cross);
  if (!cov.ok()) return cov.status();
  const MarginalCovariances& c = cov.value();
  const int i2 = s2 < 0 ? -1 : (s1 >= 0 ? 1 : 0);  // index of feature 2 in the cross lists
  EstimatorSeries series;
  series.name = "batch";
  for (int k = 0; k < p.num_keyframes(); ++k) {
    FeatureBlocks f;
    if (s1 >= 0) f.m1 = c.landmarks[static_cast<std::size_t>(s1)];
    if (s2 >= 0) {
      f.m2 = c.landmarks[static_cast<std::size_t>(s2)];
      f.p_m2 = c.state_landmark[static_cast<std::size_t>(i2)][static_cast<std::size_t>(k)].topRows<3>();
    }
    if (s1 >= 0 && s2 >= 0) f.m1_m2 = c.landmark_landmark.block<3, 3>(0, 3);
    series.t_ns.push_back(p.keyframe_time(k));
    series.states.push_back(p.State(k));
    series.uncertainty.push_back(Uncertainty(p.State(k), c.states[static_cast<std::size_t>(k)], f));
  }
  r.wall_time_s += c.seconds;
  r.covariances = std::move(cov).value();
  series.summary = RefineSummaryJson(r, EvaluateAgainstTruth(dataset, r));
  return series;
}

void AppendVector(std::ostringstream& out, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out << ',';
    if (std::isfinite(v[i])) out << v[i];
  }
}

}  // namespace

StatusOr<PaperReproduction> ReproducePaperFigures(const Dataset& dataset, const PaperReproductionOptions& options) {
  StatusOr<GroundTruth> truth = GroundTruth::FromDataset(dataset);
  if (!truth.ok()) return truth.status();
  PaperReproduction out;
  EkfOptions simulation, frozen, standard, fej, invariant;
  simulation.variant = frozen.variant = EkfVariant::kTruth;
  frozen.frozen_geometry_s = options.pwcs_segment_s;
  fej.variant = EkfVariant::kFej;
  invariant.variant = EkfVariant::kInvariant;
  // The figures' filters start where the paper's do: at P0, from the true
  // state (no aligned start).
  standard.alignment = fej.alignment = invariant.alignment = StartAlignment::kOff;
  const std::pair<EkfOptions, const char*> filters[] = {{simulation, "covariance_simulation"},
                                                        {frozen, "covariance_simulation_pwcs"},
                                                        {standard, "ekf"},
                                                        {fej, "fej_ekf"},
                                                        {invariant, "invariant_ekf"}};
  for (const auto& [filter, name] : filters) {
    StatusOr<EstimatorSeries> s = RunFilter(dataset, filter, options, name);
    if (!s.ok()) return Status::Error(std::string(name) + ": " + s.status().message());
    out.estimators.push_back(std::move(s).value());
  }
  StatusOr<EstimatorSeries> batch = RunBatch(dataset, options);
  if (!batch.ok()) return Status::Error("batch: " + batch.status().message());
  out.estimators.push_back(std::move(batch).value());

  const DatasetConfig& c = dataset.config;
  const InsTrajectory ins = Mechanize(c.initial, dataset.imu, c.gravity_n(), c.biases.value_or(ImuBiases{}));
  for (std::size_t k = 0; k < ins.t_ns.size(); k += 10) {
    if (!truth.value().Covers(ins.t_ns[k])) continue;
    out.truth_t_ns.push_back(ins.t_ns[k]);
    out.truth_p_n.push_back(truth.value().At(ins.t_ns[k]).p_n);
    out.ins_p_n.push_back(ins.states[k].p_n);
  }
  return out;
}

Status WritePaperCsv(const std::string& dir, const PaperReproduction& r) {
  std::ostringstream std_csv;
  std_csv.precision(9);
  std_csv << "#t [s],estimator,dp_x [m],dp_y [m],dp_z [m],dv_x [m/s],dv_y [m/s],dv_z [m/s],roll [rad],"
             "pitch [rad],yaw [rad],m1_x [m],m1_y [m],m1_z [m],m2_x [m],m2_y [m],m2_z [m],"
             "m2_minus_p_x [m],m2_minus_p_y [m],m2_minus_p_z [m],m2_minus_m1_x [m],m2_minus_m1_y [m],"
             "m2_minus_m1_z [m]\n";
  for (const EstimatorSeries& s : r.estimators) {
    for (std::size_t k = 0; k < s.t_ns.size(); ++k) {
      const EpochUncertainty& u = s.uncertainty[k];
      std_csv << ToSeconds(s.t_ns[k]) << ',' << s.name;
      AppendVector(std_csv, u.vehicle_std);
      AppendVector(std_csv, u.feature1_std);
      AppendVector(std_csv, u.feature2_std);
      AppendVector(std_csv, u.feature2_relative_std);
      AppendVector(std_csv, u.baseline_std);
      std_csv << '\n';
    }
  }
  if (Status s = WriteFileAtomically(dir + "/paper_std.csv", std_csv.str()); !s.ok()) return s;

  std::ostringstream traj;
  traj.precision(10);
  traj << "#t [s],source,x [m],y [m],z [m]\n";
  const auto row = [&](TimeNs t, const std::string& source, const Eigen::Vector3d& p) {
    traj << ToSeconds(t) << ',' << source << ',' << p.x() << ',' << p.y() << ',' << p.z() << '\n';
  };
  for (std::size_t k = 0; k < r.truth_t_ns.size(); ++k) row(r.truth_t_ns[k], "truth", r.truth_p_n[k]);
  for (std::size_t k = 0; k < r.truth_t_ns.size(); ++k) row(r.truth_t_ns[k], "ins", r.ins_p_n[k]);
  for (const EstimatorSeries& s : r.estimators) {
    if (s.name.rfind("covariance_simulation", 0) == 0) continue;  // its trajectory is the truth
    for (std::size_t k = 0; k < s.t_ns.size(); k += 4) row(s.t_ns[k], s.name, s.states[k].p_n);
  }
  return WriteFileAtomically(dir + "/paper_trajectories.csv", traj.str());
}

}  // namespace obslam::evaluation
