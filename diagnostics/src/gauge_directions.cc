#include "obslam/diagnostics/gauge_directions.h"

#include <cmath>
#include <algorithm>
#include <numeric>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <glog/logging.h>

#include "obslam/core/ins_bias_error_model.h"

#include "obslam/core/yaw_translation.h"
#include "obslam/diagnostics/numerical_rank.h"

namespace obslam {

namespace {

constexpr double kHalfPi = 1.5707963267948966;
// Singular values of N_0 (N orthonormal) below this are null directions that
// do not touch the first state.
constexpr double kTouchesFirstState = 1e-8;
// The remainder (I - E E^T) N of N outside the named directions E (which lie
// in N to the angle tolerance) has singular values ~1 for the directions
// left over and at most ~the tolerance for the named ones.
constexpr double kRemainder = 0.5;

}  // namespace

std::vector<GaugeDirection> GaugeDictionary(const StateLayout& layout, const NavState& first_state, bool scale) {
  std::vector<GaugeDirection> dictionary;
  const Eigen::Matrix<double, 9, 6> T = WorldMotionTangent(first_state);  // e_x, e_y, e_z, a_x, a_y, a_z
  const auto add = [&](std::string name, const Eigen::Matrix<double, 9, 1>& x0, const char* unit) {
    GaugeDirection g;
    g.name = std::move(name);
    g.x0 = Eigen::VectorXd::Zero(layout.vehicle_dim());
    g.x0.head<9>() = x0;
    g.unit = unit;
    g.always_reported = g.unit != "m/s";
    dictionary.push_back(std::move(g));
  };
  add("translation_x", T.col(0), "m");
  add("translation_y", T.col(1), "m");
  add("translation_z", T.col(2), "m");
  add("yaw", T.col(5), "rad");
  add("roll", T.col(3), "rad");
  add("pitch", T.col(4), "rad");
  if (scale) {
    if (std::optional<GaugeDirection> g = ScaleDirection(first_state, layout.vehicle_dim())) dictionary.push_back(*g);
  }
  const char* const axis[3] = {"velocity_x", "velocity_y", "velocity_z"};
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix<double, 9, 1> x0 = Eigen::Matrix<double, 9, 1>::Zero();
    x0[3 + i] = 1.0;
    add(axis[i], x0, "m/s");
  }
  for (int l = 0; l < layout.num_landmarks(); ++l) {
    GaugeDirection g;
    g.name = "landmark_" + std::to_string(layout.landmark_ids[static_cast<std::size_t>(l)]);
    g.unit = "m";
    g.landmark = l;
    g.offset = layout.LandmarkOffset(l);
    dictionary.push_back(std::move(g));
  }
  return dictionary;
}

std::optional<GaugeDirection> ScaleDirection(const NavState& first_state, int vehicle_dim) {
  if (first_state.v_n.norm() < kScaleMinSpeed) return std::nullopt;
  GaugeDirection g;
  g.name = "scale";
  g.x0 = Eigen::VectorXd::Zero(vehicle_dim);
  g.x0.segment<3>(3) = first_state.v_n;
  g.unit = "1";
  g.always_reported = true;
  return g;
}

bool WithinSpan(const Eigen::MatrixXd& directions, const Eigen::MatrixXd& span, double angle_tolerance_rad) {
  if (directions.cols() == 0) return true;
  if (span.cols() == 0) return false;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(span, Eigen::ComputeThinU);
  const RankDecision d = DecideRank(svd.singularValues(), RankOptions{1e-9});
  const Eigen::MatrixXd E = svd.matrixU().leftCols(d.rank);
  for (Eigen::Index i = 0; i < directions.cols(); ++i) {
    const Eigen::VectorXd v = directions.col(i);
    if ((v - E * (E.transpose() * v)).norm() >= std::sin(angle_tolerance_rad) * v.norm()) return false;
  }
  return true;
}

std::vector<GaugeDirection> BiasDirections(const NavState& first_state, const Eigen::Vector3d& g_n) {
  std::vector<GaugeDirection> entries;
  const Eigen::Matrix<double, 9, 6> T = WorldMotionTangent(first_state);
  const auto add = [&](std::string name, const Eigen::Matrix<double, 15, 1>& x0, const char* unit, bool always) {
    GaugeDirection g;
    g.name = std::move(name);
    g.x0 = x0;
    g.unit = unit;
    g.always_reported = always;
    entries.push_back(std::move(g));
  };
  const char* const tilts[2] = {"roll_accel_bias", "pitch_accel_bias"};
  for (int i = 0; i < 2; ++i) {
    Eigen::Matrix<double, 15, 1> x0 = Eigen::Matrix<double, 15, 1>::Zero();
    x0.head<9>() = T.col(3 + i);
    x0.segment<3>(kAccelBias) = first_state.C_nb.transpose() * g_n.cross(Eigen::Vector3d::Unit(i));
    add(tilts[i], x0, "rad", true);
  }
  const char* const axes[6] = {"accel_bias_x", "accel_bias_y", "accel_bias_z", "gyro_bias_x", "gyro_bias_y", "gyro_bias_z"};
  for (int i = 0; i < 6; ++i) {
    Eigen::Matrix<double, 15, 1> x0 = Eigen::Matrix<double, 15, 1>::Zero();
    x0[kAccelBias + i] = 1.0;
    add(axes[i], x0, i < 3 ? "m/s^2" : "rad/s", false);
  }
  return entries;
}

NullSpaceColumns NullSpaceColumns::Of(const StateLayout& layout) {
  NullSpaceColumns c;
  c.first_state.resize(static_cast<std::size_t>(layout.vehicle_dim()));
  std::iota(c.first_state.begin(), c.first_state.end(), layout.VehicleOffset(0));
  c.name = [layout](int column) { return layout.ColumnName(column); };
  return c;
}

namespace {

// The null space's rows `rows` (of n): those rows of N, then a unit column
// for each axis among them (the axes are ascending).
struct GatheredRows {
  Eigen::MatrixXd rows;
  std::vector<int> axes;  // the axes in those rows, in the order of their columns
};
GatheredRows Gather(const Eigen::MatrixXd& null_space, const std::vector<int>& null_axes,
                    const std::vector<int>& rows) {
  GatheredRows g;
  for (int r : rows) {
    if (std::binary_search(null_axes.begin(), null_axes.end(), r)) g.axes.push_back(r);
  }
  g.rows = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()),
                                 null_space.cols() + static_cast<Eigen::Index>(g.axes.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    g.rows.row(r).head(null_space.cols()) = null_space.row(rows[i]);
    const auto axis = std::find(g.axes.begin(), g.axes.end(), rows[i]);
    if (axis != g.axes.end()) g.rows(r, null_space.cols() + (axis - g.axes.begin())) = 1.0;
  }
  return g;
}

}  // namespace

GaugeMembership Membership(const GaugeDirection& gauge, const Eigen::MatrixXd& null_space,
                           const std::vector<int>& null_axes, const NullSpaceColumns& columns,
                           double angle_tolerance_rad) {
  GaugeMembership m;
  const Eigen::Index n = null_space.rows();
  m.directions = Eigen::MatrixXd(n, 0);
  if (null_space.cols() == 0 && null_axes.empty()) {
    m.max_angle_rad = kHalfPi;
    return m;
  }
  if (gauge.is_landmark()) {
    // The landmark's own axes: sin^2 of the angles to N are the eigenvalues of
    // I - N_l N_l^T, N_l the landmark's three rows of N.
    const Eigen::MatrixXd Nl = Gather(null_space, null_axes, {gauge.offset, gauge.offset + 1, gauge.offset + 2}).rows;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Eigen::Matrix3d::Identity() - Nl * Nl.transpose());
    const Eigen::Vector3d angles = eig.eigenvalues().cwiseMax(0.0).cwiseMin(1.0).cwiseSqrt().array().asin();
    m.max_angle_rad = angles.maxCoeff();
    for (int i = 0; i < 3; ++i) {
      if (angles[i] >= angle_tolerance_rad) continue;
      ++m.free_dimensions;
      Eigen::VectorXd axis = Eigen::VectorXd::Zero(n);
      axis.segment<3>(gauge.offset) = eig.eigenvectors().col(i);
      m.directions.conservativeResize(n, m.directions.cols() + 1);
      m.directions.rightCols(1) = axis;
    }
    return m;
  }
  const auto dim = static_cast<int>(columns.first_state.size());
  CHECK_EQ(dim, gauge.x0.size()) << gauge.name << ": a dictionary entry of another state layout";
  const GatheredRows first = Gather(null_space, null_axes, columns.first_state);
  const Eigen::MatrixXd& N0 = first.rows;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(N0, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Eigen::Index r = 0;
  while (r < svd.singularValues().size() && svd.singularValues()[r] > kTouchesFirstState) ++r;
  const Eigen::MatrixXd U = svd.matrixU().leftCols(r);
  const Eigen::VectorXd d = gauge.x0.normalized();
  const double sine = (d - U * (U.transpose() * d)).norm();
  m.max_angle_rad = std::asin(std::min(1.0, sine));
  if (m.max_angle_rad >= angle_tolerance_rad) return m;
  m.free_dimensions = 1;
  const Eigen::VectorXd a = svd.matrixV().leftCols(r) *
                            (svd.singularValues().head(r).cwiseInverse().asDiagonal() * (U.transpose() * gauge.x0));
  m.directions = null_space * a.head(null_space.cols());
  for (std::size_t i = 0; i < first.axes.size(); ++i) {
    m.directions(first.axes[i], 0) += a[null_space.cols() + static_cast<Eigen::Index>(i)];
  }
  return m;
}

int NullSpaceDescription::count() const {
  return std::accumulate(gauge_dimensions.begin(), gauge_dimensions.end(), 0) + static_cast<int>(unexplained.size());
}

namespace {

constexpr std::size_t kListedLandmarkEntries = 6;

// "1607 whole landmarks, 3 axes each (landmark_16, landmark_18, landmark_24, ...)".
std::string CountedText(const std::vector<std::string>& names, const std::string& kind) {
  std::string out = std::to_string(names.size()) + " " + kind + " (";
  for (std::size_t i = 0; i < 3; ++i) out += names[i] + ", ";
  return out + "...)";
}

}  // namespace

std::string NullSpaceDescription::Text() const {
  std::string out;
  const auto add = [&out](const std::string& text) { out += (out.empty() ? "" : ", ") + text; };
  const auto is_whole = [this](std::size_t i) { return gauge_is_landmark[i] && gauge_dimensions[i] == 3; };
  const auto is_depth = [this](std::size_t i) { return gauge_is_landmark[i] && gauge_dimensions[i] == 1; };
  std::vector<std::string> whole_landmarks, depths;
  for (std::size_t i = 0; i < gauges.size(); ++i) {
    if (is_whole(i)) whole_landmarks.push_back(gauges[i]);
    if (is_depth(i)) depths.push_back(gauges[i]);
  }
  const bool count_whole = whole_landmarks.size() > kListedLandmarkEntries;
  const bool count_depths = depths.size() > kListedLandmarkEntries;
  for (std::size_t i = 0; i < gauges.size(); ++i) {
    if ((count_whole && is_whole(i)) || (count_depths && is_depth(i))) continue;
    add(gauges[i] + (gauge_dimensions[i] > 1 ? " (" + std::to_string(gauge_dimensions[i]) + " axes)" : ""));
  }
  if (count_whole) add(CountedText(whole_landmarks, "whole landmarks, 3 axes each"));
  if (count_depths) add(CountedText(depths, "landmark depths"));
  for (const std::string& u : unexplained) add("unexplained [" + u + "]");
  return out.empty() ? "(none)" : out;
}

NullSpaceDescription DescribeNullSpace(const std::vector<GaugeDirection>& dictionary,
                                       const Eigen::MatrixXd& null_space, const std::vector<int>& null_axes,
                                       const NullSpaceColumns& columns, double angle_tolerance_rad) {
  NullSpaceDescription description;
  const Eigen::Index n = null_space.rows();
  if (null_space.cols() == 0 && null_axes.empty()) return description;
  // Landmarks wholly in N (never observed, say) are explained by their own
  // coordinate axes: their rows leave the remainder exactly, so that the rest
  // is worked out on the other rows (few, where most landmarks are never seen).
  std::vector<bool> row_explained(static_cast<std::size_t>(n), false);
  std::vector<Eigen::VectorXd> explained;  // the other named directions
  Eigen::MatrixXd vehicle_explained(n, 0);  // (landmark entries' axes are disjoint from all others)
  for (const GaugeDirection& g : dictionary) {
    const GaugeMembership m = Membership(g, null_space, null_axes, columns, angle_tolerance_rad);
    if (m.free_dimensions == 0) continue;
    if (!g.is_landmark()) {
      if (!m.unobservable(g) || WithinSpan(m.directions, vehicle_explained, angle_tolerance_rad)) continue;
      Eigen::MatrixXd grown(n, vehicle_explained.cols() + m.directions.cols());
      grown << vehicle_explained, m.directions;
      vehicle_explained = grown;
    }
    if (g.is_landmark() && m.unobservable(g)) {
      for (int i = 0; i < 3; ++i) row_explained[static_cast<std::size_t>(g.offset + i)] = true;
    } else {
      for (Eigen::Index i = 0; i < m.directions.cols(); ++i) explained.push_back(m.directions.col(i));
    }
    // A landmark with one free axis: its depth along the one ray that sees it.
    description.gauges.push_back(g.is_landmark() && m.free_dimensions == 1 ? g.name + "_depth" : g.name);
    description.gauge_dimensions.push_back(m.free_dimensions);
    description.gauge_is_landmark.push_back(g.is_landmark());
  }
  // The part of N not spanned by the named directions (which lie in N), on
  // the rows not explained whole. The axes explain their own rows (a
  // landmark's, whole); an axis not explained so is a remainder direction.
  // The restricted rows of N span at most N's dimension less 3 per landmark
  // it holds whole (explained rows that are not axes).
  std::vector<Eigen::Index> rows;
  std::vector<int> remaining_axes;
  Eigen::Index explained_in_basis = 0;
  for (Eigen::Index r = 0; r < n; ++r) {
    const bool axis = std::binary_search(null_axes.begin(), null_axes.end(), r);
    if (row_explained[static_cast<std::size_t>(r)]) {
      explained_in_basis += axis ? 0 : 1;
      continue;
    }
    rows.push_back(r);
    if (axis) remaining_axes.push_back(static_cast<int>(r));
  }
  const auto restrict = [&rows](const Eigen::MatrixXd& X) {
    Eigen::MatrixXd Y(static_cast<Eigen::Index>(rows.size()), X.cols());
    for (std::size_t i = 0; i < rows.size(); ++i) Y.row(static_cast<Eigen::Index>(i)) = X.row(rows[i]);
    return Y;
  };
  // An orthonormal basis of their range from a random sketch (seeded: the
  // same description every run) stands in for them.
  const Eigen::Index sketch = std::min<Eigen::Index>(null_space.cols(), null_space.cols() - explained_in_basis + 8);
  Eigen::MatrixXd remainder;
  if (sketch < null_space.cols() && !rows.empty()) {
    std::mt19937 rng(1);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd omega(null_space.cols(), sketch);
    for (Eigen::Index j = 0; j < omega.cols(); ++j) {
      for (Eigen::Index i = 0; i < omega.rows(); ++i) omega(i, j) = normal(rng);
    }
    const Eigen::BDCSVD<Eigen::MatrixXd> range(restrict(null_space * omega), Eigen::ComputeThinU);
    remainder = range.matrixU().leftCols(DecideRank(range.singularValues(), RankOptions{1e-9}).rank);
  } else {
    remainder = restrict(null_space);
  }
  if (!remaining_axes.empty()) {
    const Eigen::Index at = remainder.cols();
    remainder.conservativeResize(static_cast<Eigen::Index>(rows.size()), at + static_cast<Eigen::Index>(remaining_axes.size()));
    remainder.rightCols(static_cast<Eigen::Index>(remaining_axes.size())).setZero();
    for (std::size_t i = 0, r = 0; i < remaining_axes.size(); ++i) {
      while (rows[r] != remaining_axes[i]) ++r;
      remainder(static_cast<Eigen::Index>(r), at + static_cast<Eigen::Index>(i)) = 1.0;
    }
  }
  if (!explained.empty() && !rows.empty()) {
    Eigen::MatrixXd E_all(n, static_cast<Eigen::Index>(explained.size()));
    for (std::size_t i = 0; i < explained.size(); ++i) E_all.col(static_cast<Eigen::Index>(i)) = explained[i];
    const Eigen::BDCSVD<Eigen::MatrixXd> svd_e(restrict(E_all), Eigen::ComputeThinU);
    const RankDecision d = DecideRank(svd_e.singularValues(), RankOptions{1e-9});
    const Eigen::MatrixXd E = svd_e.matrixU().leftCols(d.rank);
    remainder -= E * (E.transpose() * remainder);
  }
  if (remainder.size() == 0) return description;
  const Eigen::BDCSVD<Eigen::MatrixXd> svd_r(remainder, Eigen::ComputeThinU);
  const Eigen::VectorXd s = svd_r.singularValues();
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s[i] <= kRemainder) continue;
    Eigen::VectorXd direction = Eigen::VectorXd::Zero(n);
    for (std::size_t r = 0; r < rows.size(); ++r) direction[rows[r]] = svd_r.matrixU()(static_cast<Eigen::Index>(r), i);
    description.unexplained.push_back(DescribeDirection(columns.name, direction));
  }
  return description;
}

}  // namespace obslam
