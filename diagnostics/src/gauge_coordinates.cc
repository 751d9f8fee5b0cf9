#include "gauge_coordinates.h"

namespace obslam::internal {

Eigen::VectorXd Multiply(const ceres::CRSMatrix& J, const Eigen::VectorXd& x) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(J.num_rows);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int i = J.rows[static_cast<std::size_t>(r)]; i < J.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      y[r] += J.values[static_cast<std::size_t>(i)] * x[J.cols[static_cast<std::size_t>(i)]];
    }
  }
  return y;
}

Eigen::MatrixXd Multiply(const ceres::CRSMatrix& J, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(J.num_rows, X.cols());
  for (int r = 0; r < J.num_rows; ++r) {
    for (int i = J.rows[static_cast<std::size_t>(r)]; i < J.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      Y.row(r) += J.values[static_cast<std::size_t>(i)] * X.row(J.cols[static_cast<std::size_t>(i)]);
    }
  }
  return Y;
}

GaugeCoordinates GaugeCoordinates::Of(SmootherProblem* p, const std::vector<LandmarkSpec>& unobserved) {
  GaugeCoordinates c;
  c.data = ExtractJacobian(p, IsData, /*free_first_state=*/true);
  for (const LandmarkSpec& lm : unobserved) c.data.AddUnobservedLandmark(lm.id);
  c.bearing_only = p->dataset().config.camera.model == CameraModel::kPinhole;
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
    c.layout_column.insert(c.layout_column.end(), b.columns.begin(), b.columns.end());
  }
  return c;
}

std::vector<GaugeDirection> GaugeCoordinates::Dictionary() const {
  std::vector<GaugeDirection> dictionary = GaugeDictionary(layout, states.front(), bearing_only);
  for (GaugeDirection& g : dictionary) {
    if (g.is_landmark()) g.offset = layout_column[static_cast<std::size_t>(g.offset)];
  }
  return dictionary;
}

NullSpaceColumns GaugeCoordinates::Columns() const {
  NullSpaceColumns columns;
  columns.first_state = data.states.front().columns;
  columns.name = [this](int column) { return data.ColumnName(column); };
  return columns;
}

}  // namespace obslam::internal
