#include "obslam/diagnostics/landmark_eliminated_tom.h"

#include <Eigen/SVD>
#include <glog/logging.h>

#include "triangular_update.h"

namespace obslam {

template <int V>
BasicLandmarkEliminatedTom<V>::BasicLandmarkEliminatedTom(int num_landmarks)
    : landmarks_(static_cast<std::size_t>(num_landmarks)) {}

template <int V>
void BasicLandmarkEliminatedTom<V>::AddVehicleRows(const VehicleRows& A) {
  column_sq_norms_ += A.colwise().squaredNorm().transpose();
  VehicleRows B = A;
  internal::AddRowsToTriangular(&R_vehicle_, B);
  rows_ += static_cast<int>(A.rows());
}

template <int V>
void BasicLandmarkEliminatedTom<V>::AddLandmarkRows(int landmark, const LandmarkRows& A) {
  CHECK(landmark >= 0 && landmark < static_cast<int>(landmarks_.size())) << "landmark index " << landmark;
  column_sq_norms_ += A.colwise().squaredNorm().transpose();
  LandmarkFactor& f = landmarks_[static_cast<std::size_t>(landmark)];
  Eigen::Matrix<double, 3, kBlock> B;
  B.template leftCols<3>().setIdentity();
  B.template rightCols<V>() = A;
  internal::AddRowsToTriangular(&f.R, B);
  ++f.blocks;
  rows_ += 3;
}

template <int V>
RankResult BasicLandmarkEliminatedTom<V>::Analyze(const RankOptions& options) const {
  MatrixV R = R_vehicle_;
  int observed = 0;
  for (const LandmarkFactor& f : landmarks_) {
    if (f.blocks == 0) continue;
    ++observed;
    MatrixV R22 = f.R.template bottomRightCorner<V, V>();
    internal::AddRowsToTriangular(&R, R22);
  }

  Eigen::Matrix<double, V, 1> d;
  for (int j = 0; j < V; ++j) d[j] = column_sq_norms_[j] > 0.0 ? 1.0 / std::sqrt(column_sq_norms_[j]) : 1.0;
  Eigen::JacobiSVD<MatrixV> svd(R * d.asDiagonal(), Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const RankDecision decision = DecideRank(s, options);

  RankResult result;
  result.columns = columns();
  result.rank = decision.rank + 3 * observed;
  result.weak = decision.weak;
  result.tolerance = decision.tolerance;
  result.gap = decision.gap;
  result.singular_values = s;

  const auto landmark_offset = [](std::size_t l) { return V + 3 * static_cast<int>(l); };
  // dm_l of the vehicle directions X: R11 dm + R12 x = 0.
  const auto landmark_rows = [](const LandmarkFactor& f, const Eigen::MatrixXd& X) -> Eigen::MatrixXd {
    const Eigen::Matrix3d R11 = f.R.template topLeftCorner<3, 3>();
    const Eigen::Matrix<double, 3, V> R12 = f.R.template topRightCorner<3, V>();
    return -R11.triangularView<Eigen::Upper>().solve(R12 * X);
  };
  const int vehicle_nullity = V - decision.rank;
  const int unobserved = static_cast<int>(landmarks_.size()) - observed;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(columns(), vehicle_nullity + 3 * unobserved);
  const Eigen::MatrixXd X = d.asDiagonal() * svd.matrixV().rightCols(vehicle_nullity);
  N.topRows(V).leftCols(vehicle_nullity) = X;
  int unobserved_col = vehicle_nullity;
  for (std::size_t l = 0; l < landmarks_.size(); ++l) {
    const LandmarkFactor& f = landmarks_[l];
    if (f.blocks == 0) {
      N.block(landmark_offset(l), unobserved_col, 3, 3).setIdentity();
      unobserved_col += 3;
      continue;
    }
    if (vehicle_nullity == 0) continue;  // (Eigen's triangular solve needs a column)
    N.block(landmark_offset(l), 0, 3, vehicle_nullity) = landmark_rows(f, X);
  }
  result.null_space = OrthonormalBasis(N);
  // Weak directions of the eliminated vehicle block, landmarks following.
  const Eigen::MatrixXd Xw = d.asDiagonal() * svd.matrixV().middleCols(decision.rank - decision.weak, decision.weak);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(columns(), decision.weak);
  W.topRows(V) = Xw;
  for (std::size_t l = 0; l < landmarks_.size() && decision.weak > 0; ++l) {
    const LandmarkFactor& f = landmarks_[l];
    if (f.blocks == 0) continue;
    W.block(landmark_offset(l), 0, 3, decision.weak) = landmark_rows(f, Xw);
  }
  result.weak_space = W.colwise().normalized();
  return result;
}

template class BasicLandmarkEliminatedTom<kVehicleErrorDim>;
template class BasicLandmarkEliminatedTom<kBiasedVehicleErrorDim>;

}  // namespace obslam
