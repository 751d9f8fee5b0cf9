#include "obslam/diagnostics/gauge_directions.h"

#include <Eigen/Geometry>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <glog/logging.h>

#include "obslam/core/ins_error_model.h"
#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/subspace.h"

namespace obslam {

namespace {

Eigen::VectorXd Translation(const StateLayout& layout, const Eigen::Vector3d& e) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(layout.columns());
  for (int k = 0; k < layout.vehicle_states; ++k) d.segment<3>(layout.VehicleOffset(k) + kPos) = e;
  for (int l = 0; l < layout.num_landmarks(); ++l) d.segment<3>(layout.LandmarkOffset(l)) = e;
  return d;
}

Eigen::VectorXd Rotation(const StateLayout& layout, const std::vector<NavState>& states,
                         const std::vector<Eigen::Vector3d>& landmarks_n, const Eigen::Vector3d& a) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(layout.columns());
  for (int k = 0; k < layout.vehicle_states; ++k) {
    const NavState& x = states[static_cast<std::size_t>(k)];
    d.segment<3>(layout.VehicleOffset(k) + kPos) = a.cross(x.p_n);
    d.segment<3>(layout.VehicleOffset(k) + kVel) = a.cross(x.v_n);
    d.segment<3>(layout.VehicleOffset(k) + kAtt) = -a;
  }
  for (int l = 0; l < layout.num_landmarks(); ++l) {
    d.segment<3>(layout.LandmarkOffset(l)) = a.cross(landmarks_n[static_cast<std::size_t>(l)]);
  }
  return d;
}

}  // namespace

std::vector<GaugeDirection> GaugeDictionary(const StateLayout& layout,
                                            const std::vector<NavState>& states,
                                            const std::vector<Eigen::Vector3d>& landmarks_n) {
  CHECK_EQ(static_cast<int>(states.size()), layout.vehicle_states);
  CHECK_EQ(static_cast<int>(landmarks_n.size()), layout.num_landmarks());
  std::vector<GaugeDirection> dictionary;
  const auto add = [&dictionary](std::string name, const Eigen::VectorXd& d) {
    dictionary.push_back({std::move(name), d.normalized(), d.norm(), -1});
  };
  add("translation_x", Translation(layout, Eigen::Vector3d::UnitX()));
  add("translation_y", Translation(layout, Eigen::Vector3d::UnitY()));
  add("translation_z", Translation(layout, Eigen::Vector3d::UnitZ()));
  add("yaw", Rotation(layout, states, landmarks_n, Eigen::Vector3d::UnitZ()));
  add("roll", Rotation(layout, states, landmarks_n, Eigen::Vector3d::UnitX()));
  add("pitch", Rotation(layout, states, landmarks_n, Eigen::Vector3d::UnitY()));
  for (int l = 0; l < layout.num_landmarks(); ++l) {
    GaugeDirection g;
    g.name = "landmark_" + std::to_string(layout.landmark_ids[static_cast<std::size_t>(l)]);
    g.landmark = l;
    g.offset = layout.LandmarkOffset(l);
    dictionary.push_back(std::move(g));
  }
  return dictionary;
}

Eigen::MatrixXd GaugeDirection::Basis(int columns) const {
  if (landmark < 0) return basis;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(columns, 3);
  B.block(offset, 0, 3, 3).setIdentity();
  return B;
}

GaugeMembership Membership(const GaugeDirection& gauge, const Eigen::MatrixXd& null_space,
                           double angle_tolerance_rad) {
  GaugeMembership m;
  if (null_space.cols() == 0) {
    m.max_angle_rad = 1.5707963267948966;
    return m;
  }
  // Angles of span(basis) against N: smallest first. With dim N < dim basis
  // only dim N dimensions can be free.
  Eigen::VectorXd angles;
  if (gauge.landmark >= 0) {
    // The landmark's own axes: sin^2 of the angles are the eigenvalues of
    // I - N_l N_l^T, N_l the landmark's three rows of N (O(nullity), not
    // O(columns); accurate to ~1e-8 rad, ample for the membership test).
    const Eigen::MatrixXd Nl = null_space.middleRows(gauge.offset, 3);
    const Eigen::Vector3d sin2 =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Eigen::Matrix3d::Identity() - Nl * Nl.transpose())
            .eigenvalues();
    angles = sin2.cwiseMax(0.0).cwiseMin(1.0).cwiseSqrt().array().asin();
    m.max_angle_rad = angles.maxCoeff();
    for (Eigen::Index i = 0; i < angles.size(); ++i) {
      if (angles[i] < angle_tolerance_rad) ++m.free_dimensions;
    }
    return m;
  }
  const Eigen::MatrixXd basis = gauge.Basis(static_cast<int>(null_space.rows()));
  if (basis.cols() <= null_space.cols()) {
    angles = PrincipalAngles(basis, null_space);
  } else {
    const Eigen::VectorXd inside = PrincipalAngles(null_space, basis);
    angles = Eigen::VectorXd::Constant(basis.cols(), 1.5707963267948966);
    angles.head(inside.size()) = inside;
  }
  m.max_angle_rad = angles.maxCoeff();
  for (Eigen::Index i = 0; i < angles.size(); ++i) {
    if (angles[i] < angle_tolerance_rad) ++m.free_dimensions;
  }
  return m;
}

NullSpaceDescription DescribeNullSpace(const StateLayout& layout,
                                       const std::vector<GaugeDirection>& dictionary,
                                       const Eigen::MatrixXd& null_space,
                                       double angle_tolerance_rad) {
  return DescribeNullSpace([&layout](int column) { return layout.ColumnName(column); }, dictionary, null_space,
                           angle_tolerance_rad);
}

NullSpaceDescription DescribeNullSpace(const ColumnNamer& column_name,
                                       const std::vector<GaugeDirection>& dictionary,
                                       const Eigen::MatrixXd& null_space,
                                       double angle_tolerance_rad) {
  NullSpaceDescription description;
  const int columns = static_cast<int>(null_space.rows());
  Eigen::MatrixXd explained(columns, 0);
  for (const GaugeDirection& g : dictionary) {
    if (!Membership(g, null_space, angle_tolerance_rad).unobservable(g)) continue;
    description.gauges.push_back(g.name);
    Eigen::MatrixXd grown(columns, explained.cols() + g.dimension());
    grown << explained, g.Basis(columns);
    explained = grown;
  }
  // The part of N not spanned by the free dictionary directions.
  if (null_space.cols() == 0) return description;
  Eigen::MatrixXd remainder = null_space;
  if (explained.cols() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd_e(explained, Eigen::ComputeThinU);
    const RankDecision d = DecideRank(svd_e.singularValues(), RankOptions{1e-9});
    const Eigen::MatrixXd E = svd_e.matrixU().leftCols(d.rank);
    remainder -= E * (E.transpose() * null_space);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd_r(remainder, Eigen::ComputeThinU);
  const Eigen::VectorXd s = svd_r.singularValues();
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s[i] > 1e-6) description.unexplained.push_back(DescribeDirection(column_name, svd_r.matrixU().col(i)));
  }
  return description;
}

}  // namespace obslam
