#include "obslam/diagnostics/landmark_eliminated_tom.h"

#include <cmath>
#include <vector>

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
typename BasicLandmarkEliminatedTom<V>::MatrixB BasicLandmarkEliminatedTom<V>::LandmarkFactor::Factor() const {
  if (general) return R;
  const double root_n = std::sqrt(static_cast<double>(blocks));
  MatrixB F = MatrixB::Zero();
  F.template topLeftCorner<3, 3>().diagonal().setConstant(root_n);
  F.template topRightCorner<3, V>() = root_n * mean;
  F.template bottomRightCorner<V, V>() = R_centred;
  return F;
}

template <int V>
template <int kRows>
void BasicLandmarkEliminatedTom<V>::AddRows(int landmark, const Eigen::Matrix<double, kRows, kBlock>& rows) {
  CHECK(landmark >= 0 && landmark < static_cast<int>(landmarks_.size())) << "landmark index " << landmark;
  column_sq_norms_ += rows.template rightCols<V>().colwise().squaredNorm().transpose();
  LandmarkFactor& f = landmarks_[static_cast<std::size_t>(landmark)];
  if (!f.general) {
    f.R = f.Factor();
    f.general = true;
  }
  Eigen::Matrix<double, kRows, kBlock> B = rows;
  internal::AddRowsToTriangular(&f.R, B);
  ++f.blocks;
  rows_ += kRows;
}

template <int V>
void BasicLandmarkEliminatedTom<V>::AddLandmarkRows(int landmark, const LandmarkRows& A) {
  CHECK(landmark >= 0 && landmark < static_cast<int>(landmarks_.size())) << "landmark index " << landmark;
  LandmarkFactor& f = landmarks_[static_cast<std::size_t>(landmark)];
  if (f.general) {
    Eigen::Matrix<double, 3, kBlock> B;
    B.template leftCols<3>().setIdentity();
    B.template rightCols<V>() = A;
    AddRows<3>(landmark, B);
    return;
  }
  column_sq_norms_ += A.colwise().squaredNorm().transpose();
  const double n = static_cast<double>(f.blocks);
  const LandmarkRows delta = A - f.mean;
  LandmarkRows B = std::sqrt(n / (n + 1.0)) * delta;
  if (f.blocks > 0) internal::AddRowsToTriangular(&f.R_centred, B);
  f.mean += delta / (n + 1.0);
  ++f.blocks;
  rows_ += 3;
}

template <int V>
void BasicLandmarkEliminatedTom<V>::AddBearingRows(int landmark, const BearingProjection& M, const LandmarkRows& A) {
  Eigen::Matrix<double, 2, kBlock> B;
  B.template leftCols<3>() = M;
  B.template rightCols<V>() = M * A;
  AddRows<2>(landmark, B);
}

namespace {

// A landmark's elimination (the header comment): dm_l = -E x + W_free c.
template <int V>
struct Elimination {
  Eigen::Matrix<double, 3, V> E;
  Eigen::MatrixXd W_free;                               // 3 x free
  Eigen::Matrix<double, Eigen::Dynamic, V> x_rows;       // u_i^T R12 of the free w_i
  int kept = 0;
};

template <int V, typename MatrixB>
Elimination<V> Eliminate(const MatrixB& R, const RankOptions& options) {
  const Eigen::Matrix3d R11 = R.template topLeftCorner<3, 3>();
  const Eigen::Matrix<double, 3, V> R12 = R.template topRightCorner<3, V>();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R11, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d s = svd.singularValues();
  Elimination<V> e;
  e.kept = DecideRank(s, options).rank;
  const Eigen::Matrix<double, 3, V> UtR12 = svd.matrixU().transpose() * R12;
  e.E.setZero();
  for (int i = 0; i < e.kept; ++i) e.E += svd.matrixV().col(i) * (UtR12.row(i) / s[i]);
  e.W_free = svd.matrixV().rightCols(3 - e.kept);
  e.x_rows = UtR12.bottomRows(3 - e.kept);
  return e;
}

}  // namespace

template <int V>
RankResult BasicLandmarkEliminatedTom<V>::Analyze(const RankOptions& options) const {
  MatrixV R = R_vehicle_;
  int landmark_rank = 0;
  int free_depths = 0;
  std::vector<Elimination<V>> eliminated(landmarks_.size());
  for (std::size_t l = 0; l < landmarks_.size(); ++l) {
    const LandmarkFactor& f = landmarks_[l];
    if (f.blocks == 0) continue;
    const MatrixB R_l = f.Factor();
    eliminated[l] = Eliminate<V>(R_l, options);
    landmark_rank += eliminated[l].kept;
    free_depths += 3 - eliminated[l].kept;
    MatrixV R22 = R_l.template bottomRightCorner<V, V>();
    internal::AddRowsToTriangular(&R, R22);
    Eigen::Matrix<double, Eigen::Dynamic, V> x_rows = eliminated[l].x_rows;
    internal::AddRowsToTriangular(&R, x_rows);
  }

  Eigen::Matrix<double, V, 1> d;
  for (int j = 0; j < V; ++j) d[j] = column_sq_norms_[j] > 0.0 ? 1.0 / std::sqrt(column_sq_norms_[j]) : 1.0;
  Eigen::JacobiSVD<MatrixV> svd(R * d.asDiagonal(), Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const RankDecision decision = DecideRank(s, options);

  RankResult result;
  result.columns = columns();
  result.rank = decision.rank + landmark_rank;
  result.weak = decision.weak;
  result.tolerance = decision.tolerance;
  result.gap = decision.gap;
  result.singular_values = s;

  const auto landmark_offset = [](std::size_t l) { return V + 3 * static_cast<int>(l); };
  const int vehicle_nullity = V - decision.rank;
  // The null basis, columns: the vehicle's null directions x (with the
  // landmark motions dm_l = -E_l x they imply), then the observed landmarks'
  // free depths; an unobserved landmark's three axes are null axes.
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(columns(), vehicle_nullity + free_depths);
  const Eigen::MatrixXd X = d.asDiagonal() * svd.matrixV().rightCols(vehicle_nullity);
  N.topRows(V).leftCols(vehicle_nullity) = X;
  int col = vehicle_nullity;
  for (std::size_t l = 0; l < landmarks_.size(); ++l) {
    if (landmarks_[l].blocks == 0) {
      for (int i = 0; i < 3; ++i) result.null_axes.push_back(landmark_offset(l) + i);
      continue;
    }
    const Elimination<V>& e = eliminated[l];
    N.block(landmark_offset(l), 0, 3, vehicle_nullity) = -e.E * X;
    N.block(landmark_offset(l), col, 3, e.W_free.cols()) = e.W_free;
    col += static_cast<int>(e.W_free.cols());
  }
  // The free depths' columns W_free (orthonormal, one landmark each) are
  // orthonormal, and orthogonal to each other, to the axes and to the vehicle
  // columns, whose landmark part -E x lies in the span of the kept w_i: only
  // the vehicle columns need orthonormalising.
  N.leftCols(vehicle_nullity) = OrthonormalBasis(N.leftCols(vehicle_nullity));
  result.null_space = std::move(N);
  // Weak directions of the eliminated vehicle block, landmarks following.
  const Eigen::MatrixXd Xw = d.asDiagonal() * svd.matrixV().middleCols(decision.rank - decision.weak, decision.weak);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(columns(), decision.weak);
  W.topRows(V) = Xw;
  for (std::size_t l = 0; l < landmarks_.size(); ++l) {
    if (landmarks_[l].blocks > 0) W.block(landmark_offset(l), 0, 3, decision.weak) = -eliminated[l].E * Xw;
  }
  result.weak_space = W.colwise().normalized();
  return result;
}

template class BasicLandmarkEliminatedTom<kVehicleErrorDim>;
template class BasicLandmarkEliminatedTom<kBiasedVehicleErrorDim>;

}  // namespace obslam
