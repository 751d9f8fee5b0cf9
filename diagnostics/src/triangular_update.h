#ifndef OBSLAM_DIAGNOSTICS_SRC_TRIANGULAR_UPDATE_H_
#define OBSLAM_DIAGNOSTICS_SRC_TRIANGULAR_UPDATE_H_

// QR update by appended rows: replaces the upper-triangular R (N x N) by the R
// factor of [R; B] (so R^T R gains B^T B), using one Householder reflection
// per column. B is overwritten (annihilated). Cost O(N^2 rows(B)).

#include <cmath>

#include <Eigen/Core>

namespace obslam::internal {

template <int N, typename DerivedB>
void AddRowsToTriangular(Eigen::Matrix<double, N, N>* R, Eigen::MatrixBase<DerivedB>& B) {
  for (int j = 0; j < N; ++j) {
    const double sigma = B.col(j).squaredNorm();
    if (sigma == 0.0) continue;
    const double alpha = (*R)(j, j);
    const double norm = std::sqrt(alpha * alpha + sigma);
    const double y = alpha > 0.0 ? -norm : norm;  // new diagonal, |y| = norm.
    const double v0 = alpha - y;
    const double scale = 2.0 / (v0 * v0 + sigma);  // 2 / (v^T v)
    for (int c = j + 1; c < N; ++c) {
      const double w = scale * (v0 * (*R)(j, c) + B.col(j).dot(B.col(c)));
      (*R)(j, c) -= w * v0;
      B.col(c) -= w * B.col(j);
    }
    (*R)(j, j) = y;
    B.col(j).setZero();
  }
}

}  // namespace obslam::internal

#endif  // OBSLAM_DIAGNOSTICS_SRC_TRIANGULAR_UPDATE_H_
