#include "obslam/diagnostics/dense_tom.h"

#include <glog/logging.h>

namespace obslam {

template <int V>
void BasicDenseTom<V>::AddVehicleRows(const VehicleRows& A) {
  blocks_.push_back({A, -1, {}});
  rows_ += static_cast<int>(A.rows());
}

template <int V>
void BasicDenseTom<V>::AddLandmarkRows(int landmark, const LandmarkRows& A) {
  CHECK(landmark >= 0 && landmark < num_landmarks_) << "landmark index " << landmark;
  blocks_.push_back({A, landmark, Eigen::Matrix3d::Identity()});
  rows_ += 3;
}

template <int V>
void BasicDenseTom<V>::AddBearingRows(int landmark, const BearingProjection& M, const LandmarkRows& A) {
  CHECK(landmark >= 0 && landmark < num_landmarks_) << "landmark index " << landmark;
  blocks_.push_back({M * A, landmark, M});
  rows_ += 2;
}

template <int V>
Eigen::MatrixXd BasicDenseTom<V>::Matrix() const {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(rows_, columns());
  int row = 0;
  for (const Block& b : blocks_) {
    const auto k = static_cast<int>(b.A.rows());
    Q.block(row, 0, k, V) = b.A;
    if (b.landmark >= 0) Q.block(row, V + 3 * b.landmark, k, 3) = b.L;
    row += k;
  }
  return Q;
}

template class BasicDenseTom<kVehicleErrorDim>;
template class BasicDenseTom<kBiasedVehicleErrorDim>;

}  // namespace obslam
