#ifndef OBSLAM_DIAGNOSTICS_DENSE_TOM_H_
#define OBSLAM_DIAGNOSTICS_DENSE_TOM_H_

// The stacked TOM as one dense matrix, (rows) x (V + 3 L), in the column order
// (x0, dm_1, ..., dm_L) of tom_rows.h. For small problems and as the reference
// the landmark-eliminated path is tested against.

#include <vector>

#include <Eigen/Core>

#include "obslam/diagnostics/tom_rows.h"

namespace obslam {

template <int kVehicleDim>
class BasicDenseTom final : public BasicTomRows<kVehicleDim> {
 public:
  using typename BasicTomRows<kVehicleDim>::VehicleRows;
  using typename BasicTomRows<kVehicleDim>::LandmarkRows;
  using typename BasicTomRows<kVehicleDim>::BearingProjection;

  explicit BasicDenseTom(int num_landmarks) : num_landmarks_(num_landmarks) {}

  void AddVehicleRows(const VehicleRows& A) override;
  void AddLandmarkRows(int landmark, const LandmarkRows& A) override;
  void AddBearingRows(int landmark, const BearingProjection& M, const LandmarkRows& A) override;

  int rows() const { return rows_; }
  int columns() const { return kVehicleDim + 3 * num_landmarks_; }
  Eigen::MatrixXd Matrix() const;

 private:
  struct Block {
    VehicleRows A;
    int landmark;  // -1 for vehicle rows.
    Eigen::Matrix<double, Eigen::Dynamic, 3> L;  // in the landmark's columns
  };
  int num_landmarks_;
  int rows_ = 0;
  std::vector<Block> blocks_;
};

using DenseTom = BasicDenseTom<kVehicleErrorDim>;
using BiasedDenseTom = BasicDenseTom<kBiasedVehicleErrorDim>;

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_DENSE_TOM_H_
