#ifndef OBSLAM_SOLVER_SRC_CERES_BLOCK_MAPS_H_
#define OBSLAM_SOLVER_SRC_CERES_BLOCK_MAPS_H_

// Eigen views of the arrays Ceres passes to CostFunction::Evaluate: residual
// vectors, and Jacobians stored row-major (residual_size x parameter_size).

#include <Eigen/Core>

namespace obslam::internal {

template <int Rows>
Eigen::Map<Eigen::Matrix<double, Rows, 1>> MapResidual(double* r) {
  return Eigen::Map<Eigen::Matrix<double, Rows, 1>>(r);
}

template <int Rows, int Cols>
Eigen::Map<Eigen::Matrix<double, Rows, Cols, Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>> MapJacobian(double* j) {
  return Eigen::Map<Eigen::Matrix<double, Rows, Cols, Cols == 1 ? Eigen::ColMajor : Eigen::RowMajor>>(j);
}

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_CERES_BLOCK_MAPS_H_
