#include "obslam/diagnostics/gauge_analysis.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "gauge_coordinates.h"
#include "gauge_tom_comparison.h"
#include "obslam/core/text_table.h"
#include "obslam/core/yaw_translation.h"
#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/problem_jacobian.h"
#include "obslam/solver/marginal_covariance.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

namespace {

using internal::GaugeCoordinates;
using internal::Multiply;

constexpr double kInf = std::numeric_limits<double>::infinity();
// The Jacobian's null bases hold their zero columns' axes (jacobian_null_space.h):
// none is apart.
const std::vector<int> kNoAxes;
// |J_F n| below this (per metre, radian or m/s of the direction) is no
// information: rounding of a factor that does not see n.
constexpr double kNoInformation = 1e-12;
// A held coordinate of a null direction below this is zero.
constexpr double kNotHeld = 1e-12;

const char kHeldFirstPose[] = "the held first position and yaw";
const char kObservable[] = "the data (observable)";

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The factors beyond the data, by kind, with their Jacobians over the data
// columns.
struct Fixer {
  std::string name;
  ceres::CRSMatrix J;
};

std::vector<Fixer> Fixers(SmootherProblem* p, const GaugeCoordinates& c) {
  std::vector<Fixer> fixers;
  for (FactorKind kind : kAllFactorKinds) {
    if (IsData(kind) || p->factors(kind).empty()) continue;
    ceres::CRSMatrix J = ExtractJacobian(p, [kind](FactorKind k) { return k == kind; }, /*free_first_state=*/true).J;
    J.num_cols = c.data.columns;
    fixers.push_back({ToString(kind), std::move(J)});
  }
  return fixers;
}

// Data columns the fixed gauge holds: the first position and yaw.
std::vector<int> HeldColumns(const SmootherProblem& p, const GaugeCoordinates& c) {
  if (p.gauge() != GaugeMode::kFixed) return {};
  const std::vector<int>& x0 = c.data.states.front().columns;
  std::vector<int> held;
  for (int i = 0; i < 9; ++i) {
    if (kGaugeHeldDirections[static_cast<std::size_t>(i)]) held.push_back(x0[static_cast<std::size_t>(i)]);
  }
  return held;
}

// The named form of one direction: a dictionary entry or its components.
std::string NameOf(const Eigen::VectorXd& w, const std::vector<GaugeDirection>& dictionary,
                   const NullSpaceColumns& columns, double angle_tolerance_rad) {
  return DescribeNullSpace(dictionary, w.normalized(), kNoAxes, columns, angle_tolerance_rad).Text();
}

// What the factors beyond the data and the held directions fix of the data
// null space N (gauge_analysis.h).
PosedNullSpace Posed(const Eigen::MatrixXd& N, const std::vector<Fixer>& fixers, const std::vector<int>& held,
                     const GaugeOptions& options, int columns) {
  PosedNullSpace out;
  out.columns = columns;
  out.data_nullity = static_cast<int>(N.cols());
  // N_h = N null(H N): exact removal of the held directions.
  Eigen::MatrixXd N_h = N;
  if (!held.empty() && N.cols() > 0) {
    Eigen::MatrixXd HN(static_cast<Eigen::Index>(held.size()), N.cols());
    for (std::size_t i = 0; i < held.size(); ++i) HN.row(static_cast<Eigen::Index>(i)) = N.row(held[i]);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(HN, Eigen::ComputeFullV);
    Eigen::Index rank = 0;
    while (rank < svd.singularValues().size() && svd.singularValues()[rank] > 1e-10) ++rank;
    N_h = N * svd.matrixV().rightCols(N.cols() - rank);
    out.held = static_cast<int>(rank);
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(0, N_h.cols());
  for (const Fixer& f : fixers) {
    const Eigen::MatrixXd A = Multiply(f.J, N_h);
    Eigen::MatrixXd grown(M.rows() + A.rows(), N_h.cols());
    grown << M, A;
    M = grown;
    out.rows += f.J.num_rows;
  }
  if (N_h.cols() == 0) {
    out.basis = out.weak_basis = N_h;
    return out;
  }
  if (M.rows() == 0) M = Eigen::MatrixXd::Zero(1, N_h.cols());  // nothing beyond the data (Eigen's SVD needs a row)
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(N_h.cols());
  s.head(svd.singularValues().size()) = svd.singularValues();
  out.singular_values = s.reverse();
  const Eigen::MatrixXd V = svd.matrixV().rowwise().reverse();  // columns ascending with s
  out.tolerance = options.null_space.relative_tolerance * (s.size() > 0 ? s[0] : 0.0);
  const NullSplit split = SplitAtGap(out.singular_values, out.tolerance, options.null_space.min_gap);
  out.gap = split.gap;
  out.basis = N_h * V.leftCols(split.null);
  out.weak_basis = N_h * V.middleCols(split.null, split.weak);
  for (int i = split.null; i < split.null + split.weak; ++i) {
    const double sv = out.singular_values[i];
    out.weak.push_back({"", sv, sv > 0.0 ? 1.0 / sv : kInf});
  }
  return out;
}

double WeakLimit(const GaugeDirection& g, const GaugeOptions& options) {
  if (g.unit == "rad") return options.weak_rotation_rad;
  if (g.unit == "m/s") return options.weak_velocity_mps;
  if (g.unit == "1") return options.weak_scale;
  return options.weak_translation_m;
}

// What fixes the null directions D (columns, at the entry's physical scale)
// of an entry: the names, the implied standard deviation along its weakest
// combination, and |J_F d| / |d| there.
void ClassifyFixers(const Eigen::MatrixXd& D, const std::vector<Fixer>& fixers, const std::vector<int>& held,
                    GaugeEntry* e) {
  bool is_held = false;
  for (int col : held) is_held = is_held || D.row(col).norm() > kNotHeld * D.norm();
  if (is_held) e->fixed_by.push_back(kHeldFirstPose);
  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(D.cols(), D.cols());
  for (const Fixer& f : fixers) {
    const Eigen::MatrixXd A = Multiply(f.J, D);
    if (A.norm() > kNoInformation * D.norm()) {
      e->fixed_by.push_back(f.name);
      information += A.transpose() * A;
    }
  }
  if (is_held) {
    e->std = 0.0;
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
  const double weakest = eig.eigenvalues()[0];
  e->std = weakest > 0.0 ? 1.0 / std::sqrt(weakest) : kInf;
  const double scale = (D * eig.eigenvectors().col(0)).norm();
  e->singular_value = weakest > 0.0 && scale > 0.0 ? std::sqrt(weakest) / scale : 0.0;
}

// Whether a direction g is free in the data: in the column-scaled
// coordinates of the null space (J_s = J D, g_s = D^{-1} g,
// jacobian_null_space.h), |J_s g_s| / |g_s| <= 1e-9 |J_s|_F (J_s has unit
// columns, so |J_s|_F bounds its largest singular value).
class DataNullTest {
 public:
  explicit DataNullTest(const ceres::CRSMatrix& J) : J_(J), scale_(Eigen::VectorXd::Zero(J.num_cols)) {
    for (std::size_t i = 0; i < J.values.size(); ++i) scale_[J.cols[i]] += std::pow(J.values[i], 2);
    scale_ = scale_.cwiseSqrt();  // column norms, D^{-1}
    frobenius_scaled_ = std::sqrt(static_cast<double>((scale_.array() > 0.0).count()));
  }
  bool operator()(const Eigen::VectorXd& g) const {
    const double gs = g.cwiseProduct(scale_).norm();
    return !(gs > 0.0 && Multiply(J_, g).norm() > 1e-9 * frobenius_scaled_ * gs);
  }

 private:
  const ceres::CRSMatrix& J_;
  Eigen::VectorXd scale_;
  double frobenius_scaled_ = 0.0;
};

// An entry given as a whole-problem direction t (data columns, at unit
// physical scale) rather than by the first state alone: exactly null in the
// data only on special flights (constant attitude, constant velocity), weakly
// observable at an estimate, so what holds it is named:
//   free          in the data null space and seen by no factor beyond it;
//   fixed         in it and held by those factors (as the other entries);
//   weakly_fixed  outside it, but with a standard deviation from the data
//                 alone, 1 / |J_data t|, above weak_limit;
//   fixed         outside it with a smaller one.
// Outside it, the data come first in fixed_by with their standard deviation
// alone, then the factors beyond the data that see it; std is that of all
// together and singular_value |J_data t|.
GaugeEntry WholeProblemEntry(std::string name, const char* unit, double weak_limit, const Eigen::VectorXd& t,
                             const GaugeCoordinates& c, const std::vector<Fixer>& fixers, const std::vector<int>& held) {
  GaugeEntry e;
  e.name = std::move(name);
  e.unit = unit;
  ClassifyFixers(t, fixers, held, &e);
  const double data_information = Multiply(c.data.J, t).norm();
  if (DataNullTest(c.data.J)(t)) {
    e.free_in_data = 1;
    if (e.fixed_by.empty()) {
      e.status = GaugeStatus::kFree;
      e.std = kInf;
    } else {
      e.status = e.std > weak_limit ? GaugeStatus::kWeaklyFixed : GaugeStatus::kFixed;
    }
    return e;
  }
  const bool weak = 1.0 / data_information > weak_limit;
  e.status = weak ? GaugeStatus::kWeaklyFixed : GaugeStatus::kFixed;
  const double prior_information = e.std > 0.0 && std::isfinite(e.std) ? 1.0 / e.std : 0.0;
  const std::string suffix = e.unit == "1" ? "" : " " + e.unit;  // (scale: relative)
  e.fixed_by.insert(e.fixed_by.begin(), std::string("the data (") + (weak ? "weakly: " : "") + "std " +
                                            FormatG(1.0 / data_information, 3) + suffix + " alone)");
  e.std = 1.0 / std::hypot(data_information, prior_information);
  e.singular_value = data_information;
  return e;
}

// Sets t's entries of keyframe states (9 per state, (dp, dv, psi)) and
// landmarks (3 each) from the given functions, in data columns.
template <typename StateFn, typename LandmarkFn>
Eigen::VectorXd WholeProblemDirection(const GaugeCoordinates& c, int keyframes, StateFn state, LandmarkFn landmark) {
  Eigen::VectorXd t = Eigen::VectorXd::Zero(c.data.columns);
  const auto set = [&t](int column, double value) {
    if (column >= 0) t[column] = value;
  };
  for (int k = 0; k < keyframes; ++k) {
    const Eigen::Matrix<double, 9, 1> x = state(k);
    for (int j = 0; j < 9; ++j) set(c.layout_column[static_cast<std::size_t>(9 * k + j)], x[j]);
  }
  for (int l = 0; l < c.layout.num_landmarks(); ++l) {
    const Eigen::Vector3d m = landmark(l);
    for (int j = 0; j < 3; ++j) set(c.layout_column[static_cast<std::size_t>(c.layout.LandmarkOffset(l) + j)], m[j]);
  }
  return t;
}

// The tilt/accelerometer-bias pairs (gauge_directions.h's BiasDirections):
// every state and estimated landmark rotated by 1 rad about nav x (nav y)
// through the first position (so the held first position does not see it),
// every bias block's accelerometer part moved by C^T (g_n x a), C the
// attitude of the block's keyframe. Exactly null in the data only at
// constant attitude.
std::vector<GaugeEntry> TiltBiasEntries(SmootherProblem* p, const GaugeCoordinates& c, const std::vector<Fixer>& fixers,
                                        const std::vector<int>& held, const GaugeOptions& options) {
  std::vector<GaugeEntry> entries;
  const Eigen::Vector3d g_n = GravityNav(p->gravity());
  const Eigen::Vector3d p0 = c.states.front().p_n;
  const char* const names[2] = {"roll_accel_bias", "pitch_accel_bias"};
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d a = Eigen::Vector3d::Unit(i);
    const Eigen::Vector3d through_p0 = -a.cross(p0);  // the translation that keeps x_0's position
    Eigen::VectorXd t = WholeProblemDirection(
        c, p->num_keyframes(),
        [&](int k) {
          Eigen::Matrix<double, 9, 1> x = WorldMotionTangent(c.states[static_cast<std::size_t>(k)]).col(3 + i);
          x.head<3>() += through_p0;
          return x;
        },
        [&](int l) -> Eigen::Vector3d {
          return WorldMotionTangent(c.landmarks_n[static_cast<std::size_t>(l)]).col(3 + i) + through_p0;
        });
    for (const JacobianBlock& b : c.data.biases) {
      if (b.offset < 0) continue;
      const Eigen::Vector3d db_a = c.states[static_cast<std::size_t>(b.index)].C_nb.transpose() * g_n.cross(a);
      for (int j = 0; j < 3; ++j) {
        if (b.columns[static_cast<std::size_t>(j)] >= 0) t[b.columns[static_cast<std::size_t>(j)]] = db_a[j];
      }
    }
    entries.push_back(WholeProblemEntry(names[i], "rad", options.weak_rotation_rad, t, c, fixers, held));
  }
  return entries;
}

// The bias axes the data leave free (gauge_analysis.h): each carried by the
// data null direction that moves the first bias block by a unit along it and
// leaves the first state (its held directions, which have no columns, aside).
std::vector<GaugeEntry> FreeBiasAxisEntries(SmootherProblem* p, const GaugeCoordinates& c, const Eigen::MatrixXd& N,
                                            const std::vector<Fixer>& fixers, const std::vector<int>& held,
                                            const GaugeOptions& options) {
  std::vector<GaugeEntry> entries;
  if (c.data.biases.empty() || c.data.biases.front().offset < 0) return entries;
  std::vector<int> all = c.data.states.front().columns;  // (x_0, b_0): 15 coordinates
  const std::vector<int>& bias_columns = c.data.biases.front().columns;
  all.insert(all.end(), bias_columns.begin(), bias_columns.end());
  NullSpaceColumns columns;
  std::vector<Eigen::Index> kept;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i] < 0) continue;
    columns.first_state.push_back(all[i]);
    kept.push_back(static_cast<Eigen::Index>(i));
  }
  for (GaugeDirection g : BiasDirections(c.states.front(), GravityNav(p->gravity()))) {
    if (g.always_reported) continue;  // the tilt/bias pairs: TiltBiasEntries
    const Eigen::VectorXd x0 = g.x0;
    g.x0.resize(static_cast<Eigen::Index>(kept.size()));
    for (std::size_t i = 0; i < kept.size(); ++i) g.x0[static_cast<Eigen::Index>(i)] = x0[kept[i]];
    const GaugeMembership m = Membership(g, N, kNoAxes, columns, options.angle_tolerance_rad);
    if (m.free_dimensions == 0) continue;
    const double weak = g.unit == std::string("m/s^2") ? options.weak_accel_bias_mps2 : options.weak_gyro_bias_rad_s;
    entries.push_back(WholeProblemEntry(g.name, g.unit.c_str(), weak, m.directions.col(0), c, fixers, held));
  }
  return entries;
}

// Pixel tracks: the world scaled about the first camera centre
// (gauge_directions.h's ScaleDirection) over every block: dp_k = p_k - p_0,
// dv_k = v_k, psi = 0, dm = m - c_0, biases unchanged. Exactly null in the
// data of a monocular flight at constant velocity and attitude; at an
// estimate of such a flight the IMU noise makes it weakly observable.
GaugeEntry ScaleEntry(SmootherProblem* p, const GaugeCoordinates& c, const std::vector<Fixer>& fixers,
                      const std::vector<int>& held, const GaugeOptions& options) {
  const NavState& x0 = c.states.front();
  const Eigen::Vector3d c0 = x0.p_n + x0.C_nb * p->dataset().config.camera.pinhole_cameras.front().r_b();
  const Eigen::VectorXd t = WholeProblemDirection(
      c, p->num_keyframes(),
      [&](int k) {
        const NavState& x = c.states[static_cast<std::size_t>(k)];
        Eigen::Matrix<double, 9, 1> d = Eigen::Matrix<double, 9, 1>::Zero();
        d.head<3>() = x.p_n - x0.p_n;
        d.segment<3>(3) = x.v_n;
        return d;
      },
      [&](int l) -> Eigen::Vector3d { return c.landmarks_n[static_cast<std::size_t>(l)] - c0; });
  return WholeProblemEntry("scale", "1", options.weak_scale, t, c, fixers, held);
}

std::vector<GaugeEntry> ClassifyGauges(const std::vector<GaugeDirection>& dictionary, const NullSpaceColumns& columns,
                                       const Eigen::MatrixXd& N_data, const PosedNullSpace& posed,
                                       const std::vector<Fixer>& fixers,
                                       const std::vector<int>& held, const GaugeOptions& options) {
  std::vector<GaugeEntry> entries;
  Eigen::MatrixXd named(N_data.rows(), 0);  // the vehicle entries' data null directions so far
  for (const GaugeDirection& g : dictionary) {
    const GaugeMembership in_data = Membership(g, N_data, kNoAxes, columns, options.angle_tolerance_rad);
    if (!g.always_reported && in_data.free_dimensions == 0) continue;  // a determined landmark or velocity
    // A direction an earlier entry names (the velocity along v_0 that scale is).
    if (!g.is_landmark() && in_data.free_dimensions > 0) {
      if (WithinSpan(in_data.directions, named, options.angle_tolerance_rad)) continue;
      Eigen::MatrixXd grown(named.rows(), named.cols() + in_data.directions.cols());
      grown << named, in_data.directions;
      named = grown;
    }
    if (g.name == "scale") continue;  // ScaleEntry: a whole-problem direction
    GaugeEntry e;
    e.name = g.name;
    e.dimension = g.dimension();
    e.unit = g.unit;
    e.free_in_data = in_data.free_dimensions;
    e.free_as_posed = Membership(g, posed.basis, kNoAxes, columns, options.angle_tolerance_rad).free_dimensions;
    if (in_data.free_dimensions == 0) {
      e.status = GaugeStatus::kFixed;
      e.fixed_by = {kObservable};
      e.std = -1.0;
      entries.push_back(std::move(e));
      continue;
    }
    ClassifyFixers(in_data.directions, fixers, held, &e);
    const bool weak_as_posed =
        Membership(g, posed.weak_basis, kNoAxes, columns, options.angle_tolerance_rad).free_dimensions > 0;
    if (e.free_as_posed > 0) {
      e.status = GaugeStatus::kFree;
      e.std = kInf;
    } else if (weak_as_posed || e.std > WeakLimit(g, options)) {
      e.status = GaugeStatus::kWeaklyFixed;
    } else {
      e.status = GaugeStatus::kFixed;
    }
    if (e.std == 0.0) e.singular_value = -1.0;  // held
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace

StatusOr<GaugeReport> AnalyzeGauges(SmootherProblem* p, const GaugeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  GaugeReport report;
  report.gauge_mode = ToString(p->gauge());
  report.covariance_gauge = CovarianceGauge(p);
  report.keyframes = p->num_keyframes();
  report.min_gap = options.null_space.min_gap;

  const GaugeCoordinates c = GaugeCoordinates::Of(p, options.unobserved_landmarks);
  report.landmarks = c.layout.num_landmarks() - static_cast<int>(options.unobserved_landmarks.size());
  report.unobserved_landmarks = static_cast<int>(options.unobserved_landmarks.size());
  for (const JacobianBlock& b : c.data.biases) report.bias_blocks += b.offset >= 0 ? 1 : 0;
  report.held = ExtractJacobian(p, [](FactorKind) { return false; }).held;

  StatusOr<JacobianNullSpace> data = ComputeJacobianNullSpace(c.data.J, options.null_space);
  if (!data.ok()) return Status::Error("data Jacobian: " + data.status().message());
  report.data = std::move(data).value();
  const std::vector<GaugeDirection> dictionary = c.Dictionary();
  const NullSpaceColumns columns = c.Columns();
  for (Eigen::Index i = 0; i < report.data.weak.cols(); ++i) {
    report.data_weak.push_back({NameOf(report.data.weak.col(i), dictionary, columns, options.angle_tolerance_rad),
                                report.data.weak_singular_values[i], -1.0});
  }

  const auto t_posed = std::chrono::steady_clock::now();
  const std::vector<Fixer> fixers = Fixers(p, c);
  const std::vector<int> held = HeldColumns(*p, c);
  report.posed = Posed(report.data.basis, fixers, held, options, c.data.columns);
  for (std::size_t i = 0; i < report.posed.weak.size(); ++i) {
    report.posed.weak[i].name = NameOf(report.posed.weak_basis.col(static_cast<Eigen::Index>(i)), dictionary,
                                       columns, options.angle_tolerance_rad);
  }
  report.posed_seconds = Seconds(t_posed);

  report.data_description =
      DescribeNullSpace(dictionary, report.data.basis, kNoAxes, columns, options.angle_tolerance_rad);
  report.posed_description =
      DescribeNullSpace(dictionary, report.posed.basis, kNoAxes, columns, options.angle_tolerance_rad);
  report.gauges =
      ClassifyGauges(dictionary, columns, report.data.basis, report.posed, fixers, held, options);
  if (c.bearing_only) report.gauges.push_back(ScaleEntry(p, c, fixers, held, options));
  if (report.bias_blocks > 0) {
    for (GaugeEntry& e : TiltBiasEntries(p, c, fixers, held, options)) report.gauges.push_back(std::move(e));
    for (GaugeEntry& e : FreeBiasAxisEntries(p, c, report.data.basis, fixers, held, options)) {
      report.gauges.push_back(std::move(e));
    }
  }
  if (Status s = internal::CompareWithToms(p, c, report.data.basis, options, &report); !s.ok()) return s;
  report.seconds = Seconds(start);
  return report;
}

std::string GaugeSummaryLine(SmootherProblem* p) {
  const GaugeCoordinates c = GaugeCoordinates::Of(p, {});
  const std::vector<Fixer> fixers = Fixers(p, c);
  const std::vector<int> held = HeldColumns(*p, c);
  // The rigid motions of the gauge group (yaw_translation.h) in data columns.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(c.data.columns, 4);
  for (int k = 0; k < p->num_keyframes(); ++k) {
    const Eigen::Matrix<double, 9, 4> B = GaugeTangent(c.states[static_cast<std::size_t>(k)]);
    for (int i = 0; i < 9; ++i) G.row(c.layout_column[static_cast<std::size_t>(9 * k + i)]) = B.row(i);
  }
  for (int l = 0; l < c.layout.num_landmarks(); ++l) {
    const Eigen::Matrix<double, 3, 4> B = GaugeTangent(c.landmarks_n[static_cast<std::size_t>(l)]);
    for (int i = 0; i < 3; ++i) {
      G.row(c.layout_column[static_cast<std::size_t>(c.layout.LandmarkOffset(l) + i)]) = B.row(i);
    }
  }
  const char* const names[4] = {"translation_x", "translation_y", "translation_z", "yaw"};
  const DataNullTest in_data_null(c.data.J);
  std::vector<std::string> free, fixed;
  std::map<std::string, int> fixed_by_count;
  for (int i = 0; i < 4; ++i) {
    const Eigen::VectorXd g = G.col(i);
    if (!in_data_null(g)) continue;  // observable
    GaugeEntry e;
    ClassifyFixers(g, fixers, held, &e);
    if (e.fixed_by.empty()) {
      free.push_back(names[i]);
    } else {
      fixed.push_back(names[i]);
      for (const std::string& b : e.fixed_by) ++fixed_by_count[b];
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
