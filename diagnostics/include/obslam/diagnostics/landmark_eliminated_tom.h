#ifndef OBSLAM_DIAGNOSTICS_LANDMARK_ELIMINATED_TOM_H_
#define OBSLAM_DIAGNOSTICS_LANDMARK_ELIMINATED_TOM_H_

// Rank and null space of a TOM with the landmarks eliminated as the rows
// stream in: cost linear in the number of row blocks, memory O(L), the stacked
// matrix never held.
//
// Landmark l's rows are [A_i | I] or, from a camera, M_i [A_i | I] in the
// columns (x0, dm_l), x0 of V columns (tom_rows.h). A QR factor of them, kept
// as one (3 + V) x (3 + V) upper-triangular R_l = [R11 R12; 0 R22] (dm_l
// columns first), is updated with each block by Householder reflections.
// While a landmark has relative-position rows only, its factor is known in
// closed form from n blocks, their mean A_bar and the factor R_c of the
// centred rows A_i - A_bar: R11 = sqrt(n) I, R12 = sqrt(n) A_bar, R22 = R_c,
// and a block updates R_c by the V-column rows sqrt(n / (n + 1)) (A - A_bar)
// (Welford's update in factored form) instead of 3 + V columns.
// Eliminating dm_l: with R11 = U S W^T, the rows U^T [R11 R12] = [S W^T |
// U^T R12] fix w_i^T dm_l = -u_i^T R12 x / s_i where s_i is above the rank
// rule (numerical_rank.h, relative to s_1), and where it is not (a landmark
// seen along one ray only: its depth) they leave w_i free (a null direction
// of its own) and constrain x alone by u_i^T R12 x. The reduced matrix over
// x0 (V columns) stacks those rows, every R22 and the vehicle-only rows, and is
// factored the same way. Then
//   rank(TOM) = rank(reduced) + the kept s_i of every observed landmark
// (3 each with relative positions), and the null space is {(x, dm): x in
// null(reduced), dm_l = -W S^+ U^T R12 x} plus the free w_i and the three
// axes of every landmark that was never observed (RankResult::null_axes: not
// formed, as most of a scenario's map may be out of every view).
//
// The reduced matrix is column-scaled with the column norms of the full TOM's
// x0 columns before its SVD (numerical_rank.h), so units do not matter; the
// singular values reported are those of the scaled reduced matrix.

#include <vector>

#include <Eigen/Core>

#include "obslam/diagnostics/numerical_rank.h"
#include "obslam/diagnostics/tom_rows.h"

namespace obslam {

template <int kVehicleDim>
class BasicLandmarkEliminatedTom final : public BasicTomRows<kVehicleDim> {
 public:
  using typename BasicTomRows<kVehicleDim>::VehicleRows;
  using typename BasicTomRows<kVehicleDim>::LandmarkRows;
  using typename BasicTomRows<kVehicleDim>::BearingProjection;

  explicit BasicLandmarkEliminatedTom(int num_landmarks);

  void AddVehicleRows(const VehicleRows& A) override;
  void AddLandmarkRows(int landmark, const LandmarkRows& A) override;
  void AddBearingRows(int landmark, const BearingProjection& M, const LandmarkRows& A) override;

  int rows() const { return rows_; }
  int columns() const { return kVehicleDim + 3 * static_cast<int>(landmarks_.size()); }
  // Rank and null space of the full TOM (see the header comment).
  RankResult Analyze(const RankOptions& options) const;

 private:
  static constexpr int kBlock = 3 + kVehicleDim;
  using MatrixV = Eigen::Matrix<double, kVehicleDim, kVehicleDim>;
  using MatrixB = Eigen::Matrix<double, kBlock, kBlock>;
  // Invariant: with general == false, R is unused and the factor is
  // (blocks, mean, R_centred) as in the header comment; with general == true,
  // R is the factor and mean, R_centred are unused.
  struct LandmarkFactor {
    int blocks = 0;
    bool general = false;
    Eigen::Matrix<double, 3, kVehicleDim> mean = Eigen::Matrix<double, 3, kVehicleDim>::Zero();
    MatrixV R_centred = MatrixV::Zero();
    MatrixB R = MatrixB::Zero();
    // The (3 + V) factor, from either form.
    MatrixB Factor() const;
  };
  template <int kRows>
  void AddRows(int landmark, const Eigen::Matrix<double, kRows, kBlock>& rows);
  std::vector<LandmarkFactor> landmarks_;
  MatrixV R_vehicle_ = MatrixV::Zero();  // factor of the vehicle-only rows.
  Eigen::Matrix<double, kVehicleDim, 1> column_sq_norms_ = Eigen::Matrix<double, kVehicleDim, 1>::Zero();
  int rows_ = 0;
};

using LandmarkEliminatedTom = BasicLandmarkEliminatedTom<kVehicleErrorDim>;
using BiasedLandmarkEliminatedTom = BasicLandmarkEliminatedTom<kBiasedVehicleErrorDim>;

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_LANDMARK_ELIMINATED_TOM_H_
