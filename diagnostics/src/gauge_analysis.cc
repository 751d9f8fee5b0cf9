#include "obslam/diagnostics/gauge_analysis.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <Eigen/SparseCore>

#include "obslam/core/pwcs_model.h"
#include "obslam/diagnostics/landmark_eliminated_tom.h"
#include "obslam/diagnostics/problem_jacobian.h"
#include "obslam/diagnostics/pwcs_observability.h"
#include "obslam/diagnostics/subspace.h"
#include "obslam/diagnostics/time_varying_observability.h"
#include "obslam/solver/linear_error_state_problem.h"
#include "obslam/solver/marginal_covariance.h"

namespace obslam {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// |J_F g| below this (per metre or radian of the gauge) is no information.
constexpr double kNoInformation = 1e-12;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Eigen::VectorXd Multiply(const ceres::CRSMatrix& J, const Eigen::VectorXd& x) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(J.num_rows);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int i = J.rows[static_cast<std::size_t>(r)]; i < J.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      y[r] += J.values[static_cast<std::size_t>(i)] * x[J.cols[static_cast<std::size_t>(i)]];
    }
  }
  return y;
}

// The columns of the data Jacobian, and the error-state layout (K states, the
// landmarks with columns) the gauge dictionary is written in.
struct Coordinates {
  ProblemJacobian data;
  StateLayout layout;
  std::vector<int> layout_column;        // layout column -> data column
  std::vector<int> problem_landmark;     // layout landmark -> problem landmark, -1 unobserved
  std::vector<int> layout_landmark_of;   // problem landmark -> layout landmark, -1 surveyed
  std::vector<NavState> states;
  std::vector<Eigen::Vector3d> landmarks_n;

  Eigen::VectorXd Embed(const Eigen::VectorXd& v) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(data.columns);
    for (Eigen::Index i = 0; i < v.size(); ++i) x[layout_column[static_cast<std::size_t>(i)]] = v[i];
    return x;
  }
  ColumnNamer Namer() const {
    return [this](int column) { return data.ColumnName(column); };
  }
};

Coordinates MakeCoordinates(SmootherProblem* p, const std::vector<LandmarkSpec>& unobserved) {
  Coordinates c;
  c.data = ExtractJacobian(p, IsData, /*free_first_state=*/true);
  for (const LandmarkSpec& lm : unobserved) c.data.AddUnobservedLandmark(lm.id);
  c.layout.vehicle_states = p->num_keyframes();
  for (int k = 0; k < p->num_keyframes(); ++k) {
    const JacobianBlock& b = c.data.states[static_cast<std::size_t>(k)];
    c.layout_column.insert(c.layout_column.end(), b.columns.begin(), b.columns.end());
    c.states.push_back(p->State(k));
  }
  c.layout_landmark_of.assign(static_cast<std::size_t>(p->num_landmarks()), -1);
  for (const JacobianBlock& b : c.data.landmarks) {
    if (b.offset < 0) continue;  // surveyed: held
    const bool observed = b.index < p->num_landmarks();
    if (observed) c.layout_landmark_of[static_cast<std::size_t>(b.index)] = c.layout.num_landmarks();
    const LandmarkSpec* u = observed ? nullptr : &unobserved[static_cast<std::size_t>(b.index - p->num_landmarks())];
    c.layout.landmark_ids.push_back(observed ? p->landmark_id(b.index) : u->id);
    c.landmarks_n.push_back(observed ? p->Landmark(b.index) : u->m_n);
    c.problem_landmark.push_back(observed ? b.index : -1);
    c.layout_column.insert(c.layout_column.end(), b.columns.begin(), b.columns.end());
  }
  return c;
}

// The dictionary of gauge_directions.h in the data Jacobian's columns.
std::vector<GaugeDirection> Dictionary(const Coordinates& c) {
  std::vector<GaugeDirection> dictionary = GaugeDictionary(c.layout, c.states, c.landmarks_n);
  for (GaugeDirection& g : dictionary) {
    if (g.landmark < 0) {
      g.basis = c.Embed(g.basis.col(0));
    } else {
      g.offset = c.layout_column[static_cast<std::size_t>(g.offset)];
    }
  }
  return dictionary;
}

// Rows of a posed-Jacobian basis placed in the data Jacobian's columns (zero
// in the held directions).
Eigen::MatrixXd PosedInDataColumns(const ProblemJacobian& posed, const ProblemJacobian& data, const Eigen::MatrixXd& N) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(data.columns, N.cols());
  const auto place = [&](const std::vector<JacobianBlock>& from, const std::vector<JacobianBlock>& to) {
    for (std::size_t b = 0; b < from.size(); ++b) {
      for (std::size_t i = 0; i < from[b].columns.size(); ++i) {
        if (from[b].columns[i] >= 0) out.row(to[b].columns[i]) = N.row(from[b].columns[i]);
      }
    }
  };
  place(posed.states, data.states);
  place(posed.biases, data.biases);
  place(posed.landmarks, data.landmarks);
  return out;
}

// A data-column vector restricted to the posed Jacobian's columns.
Eigen::VectorXd DataToPosed(const ProblemJacobian& posed, const ProblemJacobian& data, const Eigen::VectorXd& x) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(posed.columns);
  const auto take = [&](const std::vector<JacobianBlock>& from, const std::vector<JacobianBlock>& to) {
    for (std::size_t b = 0; b < from.size(); ++b) {
      for (std::size_t i = 0; i < from[b].columns.size(); ++i) {
        if (from[b].columns[i] >= 0) out[from[b].columns[i]] = x[to[b].columns[i]];
      }
    }
  };
  take(posed.states, data.states);
  take(posed.biases, data.biases);
  take(posed.landmarks, data.landmarks);
  return out;
}

// The factors that can fix a gauge, with their Jacobians over the data columns.
struct Fixer {
  std::string name;
  ceres::CRSMatrix J;
};

std::vector<Fixer> Fixers(SmootherProblem* p, const Coordinates& c) {
  std::vector<Fixer> fixers;
  for (FactorKind kind : kAllFactorKinds) {
    if (!IsAbsolute(kind) || p->factors(kind).empty()) continue;
    ceres::CRSMatrix J = ExtractJacobian(p, [kind](FactorKind k) { return k == kind; }, /*free_first_state=*/true).J;
    J.num_cols = c.data.columns;
    fixers.push_back({ToString(kind), std::move(J)});
  }
  return fixers;
}

// Data columns the fixed gauge holds: the first position and yaw.
std::vector<int> HeldColumns(const SmootherProblem& p, const Coordinates& c) {
  if (p.gauge() != GaugeMode::kFixed) return {};
  const std::vector<int>& x0 = c.data.states.front().columns;
  return {x0[0], x0[1], x0[2], x0[8]};
}

const char kHeldFirstPose[] = "the held first position and yaw";
const char kObservable[] = "the data (observable)";

// What fixes the physical direction `g` (data columns) that the data leave
// free: the names, and the standard deviation they imply along it.
void ClassifyFixers(const Eigen::VectorXd& g, const std::vector<Fixer>& fixers, const std::vector<int>& held,
                    std::vector<std::string>* fixed_by, double* std) {
  bool is_held = false;
  for (int col : held) is_held = is_held || std::abs(g[col]) > kNoInformation * g.norm();
  if (is_held) fixed_by->push_back(kHeldFirstPose);
  double information = 0.0;
  for (const Fixer& f : fixers) {
    const double s = Multiply(f.J, g).squaredNorm();
    if (std::sqrt(s) > kNoInformation) {
      fixed_by->push_back(f.name);
      information += s;
    }
  }
  *std = is_held ? 0.0 : (information > 0.0 ? 1.0 / std::sqrt(information) : kInf);
}

// Landmark entry: the standard deviation the fixers imply along the weakest
// axis of landmark columns [offset, offset + 3).
void ClassifyLandmarkFixers(int offset, const std::vector<Fixer>& fixers, std::vector<std::string>* fixed_by,
                            double* std) {
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (const Fixer& f : fixers) {
    Eigen::MatrixXd A(f.J.num_rows, 3);
    for (int i = 0; i < 3; ++i) A.col(i) = Multiply(f.J, Eigen::VectorXd::Unit(f.J.num_cols, offset + i));
    if (A.norm() > kNoInformation) {
      fixed_by->push_back(f.name);
      information += A.transpose() * A;
    }
  }
  const double weakest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(information).eigenvalues()[0];
  *std = weakest > 0.0 ? 1.0 / std::sqrt(weakest) : kInf;
}

std::vector<GaugeEntry> ClassifyGauges(SmootherProblem* p, const Coordinates& c,
                                       const std::vector<GaugeDirection>& dictionary, const Eigen::MatrixXd& N_data,
                                       const Eigen::MatrixXd& N_posed, const ProblemJacobian& posed,
                                       const GaugeOptions& options) {
  const std::vector<Fixer> fixers = Fixers(p, c);
  const std::vector<int> held = HeldColumns(*p, c);
  std::vector<GaugeEntry> entries;
  for (const GaugeDirection& g : dictionary) {
    const GaugeMembership in_data = Membership(g, N_data, options.angle_tolerance_rad);
    if (g.landmark >= 0 && in_data.free_dimensions == 0) continue;  // a determined landmark
    GaugeEntry e;
    e.name = g.name;
    e.dimension = g.dimension();
    e.free_in_data = in_data.free_dimensions;
    e.free_as_posed = Membership(g, N_posed, options.angle_tolerance_rad).free_dimensions;
    e.unit = g.landmark >= 0 || g.name.rfind("translation", 0) == 0 ? "m" : "rad";
    if (g.landmark < 0) {
      e.singular_value = Multiply(posed.J, DataToPosed(posed, c.data, g.basis.col(0))).norm();
    }
    if (!in_data.unobservable(g)) {
      e.status = GaugeStatus::kFixed;
      e.fixed_by = {kObservable};
      e.std = -1.0;
      entries.push_back(std::move(e));
      continue;
    }
    if (g.landmark < 0) {
      ClassifyFixers(g.basis.col(0) * g.physical_norm, fixers, held, &e.fixed_by, &e.std);
    } else {
      ClassifyLandmarkFixers(g.offset, fixers, &e.fixed_by, &e.std);
    }
    const double weak = e.unit == "m" ? options.weak_translation_m : options.weak_rotation_rad;
    if (e.fixed_by.empty()) {
      e.status = GaugeStatus::kFree;
      e.std = kInf;
    } else {
      e.status = e.std > weak ? GaugeStatus::kWeaklyFixed : GaugeStatus::kFixed;
    }
    if (e.std == 0.0) e.singular_value = -1.0;  // held
    entries.push_back(std::move(e));
  }
  return entries;
}

// Orthonormal basis of the rows `rows` of N (its restriction), by SVD.
Eigen::MatrixXd Restrict(const Eigen::MatrixXd& N, const std::vector<int>& rows) {
  Eigen::MatrixXd R(static_cast<Eigen::Index>(rows.size()), N.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) R.row(static_cast<Eigen::Index>(i)) = N.row(rows[i]);
  if (R.cols() == 0) return R;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeThinU);
  Eigen::Index rank = 0;
  while (rank < svd.singularValues().size() && svd.singularValues()[rank] > 1e-8) ++rank;
  return svd.matrixU().leftCols(rank);
}

// Rows (x_0, landmarks) of the data columns, in TOM order.
std::vector<int> TomRowsOfData(const Coordinates& c) {
  std::vector<int> rows(c.layout_column.begin(), c.layout_column.begin() + 9);
  rows.insert(rows.end(), c.layout_column.begin() + 9 * c.layout.vehicle_states, c.layout_column.end());
  return rows;
}

void Compare(const Eigen::MatrixXd& jacobian, const RankResult& tom, const Coordinates& c,
             const GaugeOptions& options, const std::string& tom_name, TomComparison* out) {
  out->computed = true;
  out->jacobian_nullity = static_cast<int>(jacobian.cols());
  out->tom_nullity = tom.nullity();
  out->tom_rank = tom.rank;
  out->tom_columns = tom.columns;
  out->max_principal_angle_rad = MaxPrincipalAngle(jacobian, tom.null_space);
  StateLayout layout{1, c.layout.landmark_ids};
  const std::vector<GaugeDirection> dictionary = GaugeDictionary(layout, {c.states.front()}, c.landmarks_n);
  out->jacobian_gauges = DescribeNullSpace(layout, dictionary, jacobian, options.angle_tolerance_rad).gauges;
  out->tom_gauges = DescribeNullSpace(layout, dictionary, tom.null_space, options.angle_tolerance_rad).gauges;
  const auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (const std::string& g : out->jacobian_gauges) {
    if (!contains(out->tom_gauges, g)) out->differences.push_back(g + ": free in the Jacobian, observable in the " + tom_name);
  }
  for (const std::string& g : out->tom_gauges) {
    if (!contains(out->jacobian_gauges, g)) out->differences.push_back(g + ": free in the " + tom_name + ", fixed in the Jacobian");
  }
}

// Per keyframe: the layout landmarks it observes.
std::vector<std::vector<int>> SeenAt(const SmootherProblem& p, const Coordinates& c) {
  std::vector<std::vector<int>> seen(static_cast<std::size_t>(p.num_keyframes()));
  for (const SmootherProblem::BodyObservation& o : p.body_observations()) {
    const int l = c.layout_landmark_of[static_cast<std::size_t>(o.landmark)];
    if (l >= 0) seen[static_cast<std::size_t>(o.keyframe)].push_back(l);
  }
  return seen;
}

}  // namespace

std::string ToString(GaugeStatus status) {
  switch (status) {
    case GaugeStatus::kFree:
      return "free";
    case GaugeStatus::kFixed:
      return "fixed";
    case GaugeStatus::kWeaklyFixed:
      return "weakly_fixed";
  }
  return "?";
}

StatusOr<GaugeReport> AnalyzeGauges(SmootherProblem* p, const GaugeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  GaugeReport report;
  report.gauge_mode = ToString(p->gauge());
  report.covariance_gauge = CovarianceGauge(p);
  report.keyframes = p->num_keyframes();

  const Coordinates c = MakeCoordinates(p, options.unobserved_landmarks);
  report.landmarks = c.layout.num_landmarks() - static_cast<int>(options.unobserved_landmarks.size());
  report.unobserved_landmarks = static_cast<int>(options.unobserved_landmarks.size());
  for (const JacobianBlock& b : c.data.biases) report.bias_blocks += b.offset >= 0 ? 1 : 0;
  ProblemJacobian posed = ExtractJacobian(p, AnyFactor);
  for (const LandmarkSpec& lm : options.unobserved_landmarks) posed.AddUnobservedLandmark(lm.id);
  report.held = posed.held;

  StatusOr<JacobianNullSpace> data = ComputeJacobianNullSpace(c.data.J, options.null_space);
  if (!data.ok()) return Status::Error("data Jacobian: " + data.status().message());
  report.data = std::move(data).value();
  StatusOr<JacobianNullSpace> as_posed = ComputeJacobianNullSpace(posed.J, options.null_space);
  if (!as_posed.ok()) return Status::Error("posed Jacobian: " + as_posed.status().message());
  report.posed = std::move(as_posed).value();
  const Eigen::MatrixXd N_posed = PosedInDataColumns(posed, c.data, report.posed.basis);

  const std::vector<GaugeDirection> dictionary = Dictionary(c);
  report.data_description = DescribeNullSpace(c.Namer(), dictionary, report.data.basis, options.angle_tolerance_rad);
  report.posed_description = DescribeNullSpace(c.Namer(), dictionary, N_posed, options.angle_tolerance_rad);
  report.gauges = ClassifyGauges(p, c, dictionary, report.data.basis, N_posed, posed, options);

  const Eigen::MatrixXd restricted = Restrict(report.data.basis, TomRowsOfData(c));
  const std::vector<std::vector<int>> seen_at = SeenAt(*p, c);
  const Eigen::Vector3d g_n = GravityNav(p->gravity());
  const RankOptions rank{options.null_space.relative_tolerance};
  if (options.compare_tom) {
    const auto t = std::chrono::steady_clock::now();
    std::vector<StateEpoch> epochs;
    for (int k = 0; k < p->num_keyframes(); ++k) {
      if (!seen_at[static_cast<std::size_t>(k)].empty()) {
        epochs.push_back({p->keyframe_time(k), c.states[static_cast<std::size_t>(k)], seen_at[static_cast<std::size_t>(k)]});
      }
    }
    LandmarkEliminatedTom tom(c.layout.num_landmarks());
    AppendTimeVaryingTomRows({p->keyframe_time(0), c.states.front(), {}}, epochs, c.landmarks_n, g_n,
                             AttitudeSign::kConsistent, &tom);
    Compare(restricted, tom.Analyze(rank), c, options, "time-varying TOM", &report.time_varying);
    report.time_varying.against = "time-varying TOM at the estimate";
    report.time_varying.seconds = Seconds(t);
  }
  if (options.compare_pwcs || options.linear_model) {
    const auto t = std::chrono::steady_clock::now();
    std::vector<TimeNs> times;
    for (int k = 0; k < p->num_keyframes(); ++k) times.push_back(p->keyframe_time(k));
    const PwcsModel model = MakePwcsModelFromStates(times, c.states, seen_at, c.landmarks_n, g_n, options.pwcs_segment_s);
    LandmarkEliminatedTom tom(c.layout.num_landmarks());
    AppendPwcsTomRows(model, PwcsOptions{}, &tom);
    const RankResult pwcs = tom.Analyze(rank);
    if (options.compare_pwcs) {
      Compare(restricted, pwcs, c, options, "PWCS TOM", &report.pwcs);
      report.pwcs.against = "the paper's PWCS TOM of the estimate (" + std::to_string(model.segments.size()) +
                            " segments)";
      report.pwcs.seconds = Seconds(t);
    }
    if (options.linear_model) {
      const auto tl = std::chrono::steady_clock::now();
      const double period = ToSeconds(times.back() - times.front()) / std::max<double>(1.0, static_cast<double>(times.size() - 1));
      std::unique_ptr<LinearErrorStateProblem> linear = LinearErrorStateProblem::Build(model, period);
      StatusOr<JacobianNullSpace> n =
          ComputeJacobianNullSpace(StackedJacobian(&linear->problem(), linear->parameter_blocks()), options.null_space);
      if (!n.ok()) return Status::Error("linear error-state problem: " + n.status().message());
      std::vector<int> rows = {0, 1, 2, 3, 4, 5, 6, 7, 8};
      for (int i = 0; i < 3 * linear->num_landmarks(); ++i) rows.push_back(9 * linear->num_states() + i);
      Compare(Restrict(n.value().basis, rows), pwcs, c, options, "PWCS TOM", &report.linear_model);
      report.linear_model.against = "the PWCS TOM (linear error-state batch problem, " +
                                    std::to_string(linear->num_states()) + " states)";
      report.linear_model.seconds = Seconds(tl);
    }
  }
  report.seconds = Seconds(start);
  return report;
}

std::string GaugeSummaryLine(SmootherProblem* p) {
  const Coordinates c = MakeCoordinates(p, {});
  const std::vector<GaugeDirection> dictionary = Dictionary(c);
  const std::vector<Fixer> fixers = Fixers(p, c);
  const std::vector<int> held = HeldColumns(*p, c);
  // A direction g is free in the data when, in the column-scaled coordinates
  // of the null space (J_s = J D, g_s = D^{-1} g, jacobian_null_space.h),
  // |J_s g_s| / |g_s| <= 1e-9 |J_s|_F: J_s has unit columns, so |J_s|_F bounds
  // its largest singular value.
  Eigen::VectorXd scale = Eigen::VectorXd::Zero(c.data.columns);  // column norms, D^{-1}
  for (std::size_t i = 0; i < c.data.J.values.size(); ++i) scale[c.data.J.cols[i]] += std::pow(c.data.J.values[i], 2);
  scale = scale.cwiseSqrt();
  const double frobenius_scaled = std::sqrt(static_cast<double>((scale.array() > 0.0).count()));
  std::vector<std::string> free, fixed;
  std::map<std::string, int> fixed_by_count;
  for (const GaugeDirection& g : dictionary) {
    if (g.landmark >= 0) continue;
    const double gs = g.basis.col(0).cwiseProduct(scale).norm();
    if (gs > 0.0 && Multiply(c.data.J, g.basis.col(0)).norm() > 1e-9 * frobenius_scaled * gs) continue;  // observable
    std::vector<std::string> by;
    double std = 0.0;
    ClassifyFixers(g.basis.col(0) * g.physical_norm, fixers, held, &by, &std);
    if (by.empty()) {
      free.push_back(g.name);
    } else {
      fixed.push_back(g.name);
      for (const std::string& b : by) ++fixed_by_count[b];
    }
  }
  std::string line;
  const auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  if (!free.empty()) line = "gauge free: " + join(free);
  if (!fixed.empty()) {
    std::vector<std::string> by;
    for (const auto& [name, count] : fixed_by_count) by.push_back(name);
    line += std::string(line.empty() ? "gauge" : ";") + " " + join(fixed) + " fixed by " + join(by);
  }
  if (line.empty()) line = "gauge: every global direction is observable from the data";
  return line;
}

}  // namespace obslam
