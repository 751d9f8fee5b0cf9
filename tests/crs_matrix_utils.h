#ifndef OBSLAM_TESTS_CRS_MATRIX_UTILS_H_
#define OBSLAM_TESTS_CRS_MATRIX_UTILS_H_

// Conversions between dense matrices and Ceres' compressed-row Jacobians
// (exact zeros left out), for tests of the sparse paths.

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

namespace obslam::testing {

inline ceres::CRSMatrix ToCrs(const Eigen::MatrixXd& A) {
  ceres::CRSMatrix J;
  J.num_rows = static_cast<int>(A.rows());
  J.num_cols = static_cast<int>(A.cols());
  J.rows.push_back(0);
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    for (Eigen::Index c = 0; c < A.cols(); ++c) {
      if (A(r, c) != 0.0) {
        J.cols.push_back(static_cast<int>(c));
        J.values.push_back(A(r, c));
      }
    }
    J.rows.push_back(static_cast<int>(J.cols.size()));
  }
  return J;
}

inline Eigen::MatrixXd ToDense(const ceres::CRSMatrix& J) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(J.num_rows, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r) {
    for (int i = J.rows[static_cast<std::size_t>(r)]; i < J.rows[static_cast<std::size_t>(r) + 1]; ++i) {
      A(r, J.cols[static_cast<std::size_t>(i)]) = J.values[static_cast<std::size_t>(i)];
    }
  }
  return A;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_CRS_MATRIX_UTILS_H_
