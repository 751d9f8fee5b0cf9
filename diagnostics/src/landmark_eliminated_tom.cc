#include "obslam/diagnostics/landmark_eliminated_tom.h"

#include <Eigen/SVD>
#include <glog/logging.h>

#include "triangular_update.h"

namespace obslam {

LandmarkEliminatedTom::LandmarkEliminatedTom(int num_landmarks)
    : landmarks_(static_cast<std::size_t>(num_landmarks)) {}

void LandmarkEliminatedTom::AddVehicleRows(const MatrixX9d& A) {
  column_sq_norms_ += A.colwise().squaredNorm().transpose();
  MatrixX9d B = A;
  internal::AddRowsToTriangular(&R_vehicle_, B);
  rows_ += static_cast<int>(A.rows());
}

void LandmarkEliminatedTom::AddLandmarkRows(int landmark, const Matrix39d& A) {
  CHECK(landmark >= 0 && landmark < static_cast<int>(landmarks_.size()))
      << "landmark index " << landmark;
  column_sq_norms_ += A.colwise().squaredNorm().transpose();
  LandmarkFactor& f = landmarks_[static_cast<std::size_t>(landmark)];
  Eigen::Matrix<double, 3, 12> B;
  B.leftCols<3>().setIdentity();
  B.rightCols<9>() = A;
  internal::AddRowsToTriangular(&f.R, B);
  ++f.blocks;
  rows_ += 3;
}

RankResult LandmarkEliminatedTom::Analyze(const RankOptions& options) const {
  Matrix9d R = R_vehicle_;
  int observed = 0;
  for (const LandmarkFactor& f : landmarks_) {
    if (f.blocks == 0) continue;
    ++observed;
    Matrix9d R22 = f.R.bottomRightCorner<9, 9>();
    internal::AddRowsToTriangular(&R, R22);
  }

  Eigen::Matrix<double, 9, 1> d;
  for (int j = 0; j < 9; ++j) {
    d[j] = column_sq_norms_[j] > 0.0 ? 1.0 / std::sqrt(column_sq_norms_[j]) : 1.0;
  }
  Eigen::JacobiSVD<Matrix9d> svd(R * d.asDiagonal(), Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const RankDecision decision = DecideRank(s, options);

  RankResult result;
  result.columns = columns();
  result.rank = decision.rank + 3 * observed;
  result.weak = decision.weak;
  result.tolerance = decision.tolerance;
  result.gap = decision.gap;
  result.singular_values = s;

  const int vehicle_nullity = 9 - decision.rank;
  const int unobserved = static_cast<int>(landmarks_.size()) - observed;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(columns(), vehicle_nullity + 3 * unobserved);
  const Eigen::MatrixXd X = d.asDiagonal() * svd.matrixV().rightCols(vehicle_nullity);
  N.topRows<9>().leftCols(vehicle_nullity) = X;
  int unobserved_col = vehicle_nullity;
  for (std::size_t l = 0; l < landmarks_.size(); ++l) {
    const int offset = LandmarkErrorOffset(static_cast<int>(l));
    const LandmarkFactor& f = landmarks_[l];
    if (f.blocks == 0) {
      N.block(offset, unobserved_col, 3, 3).setIdentity();
      unobserved_col += 3;
      continue;
    }
    // R11 dm + R12 x = 0.
    if (vehicle_nullity == 0) continue;  // (Eigen's triangular solve needs a column)
    const Eigen::Matrix3d R11 = f.R.topLeftCorner<3, 3>();
    const Matrix39d R12 = f.R.topRightCorner<3, 9>();
    N.block(offset, 0, 3, vehicle_nullity) =
        -R11.triangularView<Eigen::Upper>().solve(R12 * X);
  }
  result.null_space = OrthonormalBasis(N);
  // Weak directions of the eliminated vehicle block, landmarks following.
  const Eigen::MatrixXd Xw = d.asDiagonal() * svd.matrixV().middleCols(decision.rank - decision.weak, decision.weak);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(columns(), decision.weak);
  W.topRows<9>() = Xw;
  for (std::size_t l = 0; l < landmarks_.size() && decision.weak > 0; ++l) {
    const LandmarkFactor& f = landmarks_[l];
    if (f.blocks == 0) continue;
    const Eigen::Matrix3d R11 = f.R.topLeftCorner<3, 3>();
    W.block(LandmarkErrorOffset(static_cast<int>(l)), 0, 3, decision.weak) =
        -R11.triangularView<Eigen::Upper>().solve(f.R.topRightCorner<3, 9>() * Xw);
  }
  result.weak_space = W.colwise().normalized();
  return result;
}

}  // namespace obslam
