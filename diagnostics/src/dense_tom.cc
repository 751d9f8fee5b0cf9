#include "obslam/diagnostics/dense_tom.h"

#include <glog/logging.h>

namespace obslam {

void DenseTom::AddVehicleRows(const MatrixX9d& A) {
  blocks_.push_back({A, -1});
  rows_ += static_cast<int>(A.rows());
}

void DenseTom::AddLandmarkRows(int landmark, const Matrix39d& A) {
  CHECK(landmark >= 0 && landmark < num_landmarks_) << "landmark index " << landmark;
  blocks_.push_back({A, landmark});
  rows_ += 3;
}

Eigen::MatrixXd DenseTom::Matrix() const {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(rows_, columns());
  int row = 0;
  for (const Block& b : blocks_) {
    const auto k = static_cast<int>(b.A.rows());
    Q.block(row, 0, k, kVehicleErrorDim) = b.A;
    if (b.landmark >= 0) {
      Q.block(row, LandmarkErrorOffset(b.landmark), 3, 3).setIdentity();
    }
    row += k;
  }
  return Q;
}

}  // namespace obslam
