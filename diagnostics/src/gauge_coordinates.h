#ifndef OBSLAM_DIAGNOSTICS_SRC_GAUGE_COORDINATES_H_
#define OBSLAM_DIAGNOSTICS_SRC_GAUGE_COORDINATES_H_

// The columns the gauge analysis works in (gauge_analysis.h): those of the
// data Jacobian, with the first state's whole tangent, and the error-state
// layout (K states, the landmarks with columns) the dictionary is written in.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/core/scenario.h"
#include "obslam/diagnostics/gauge_directions.h"
#include "obslam/diagnostics/problem_jacobian.h"
#include "obslam/diagnostics/state_layout.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam::internal {

struct GaugeCoordinates {
  ProblemJacobian data;
  StateLayout layout;
  std::vector<int> layout_column;        // layout column -> data column
  std::vector<int> layout_landmark_of;   // problem landmark -> layout landmark, -1 surveyed
  std::vector<NavState> states;
  std::vector<Eigen::Vector3d> landmarks_n;
  bool bearing_only = false;  // pixel tracks: the dictionary has `scale`

  static GaugeCoordinates Of(SmootherProblem* p, const std::vector<LandmarkSpec>& unobserved);
  // The dictionary of gauge_directions.h in the data columns, and those columns.
  std::vector<GaugeDirection> Dictionary() const;
  NullSpaceColumns Columns() const;
};

// y = J x for a CRS matrix.
Eigen::VectorXd Multiply(const ceres::CRSMatrix& J, const Eigen::VectorXd& x);
Eigen::MatrixXd Multiply(const ceres::CRSMatrix& J, const Eigen::MatrixXd& X);

}  // namespace obslam::internal

#endif  // OBSLAM_DIAGNOSTICS_SRC_GAUGE_COORDINATES_H_
