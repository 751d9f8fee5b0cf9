#ifndef OBSLAM_DIAGNOSTICS_DENSE_TOM_H_
#define OBSLAM_DIAGNOSTICS_DENSE_TOM_H_

// The stacked TOM as one dense matrix, (rows) x (9 + 3 L), in the column order
// (dp, dv, psi, dm_1, ..., dm_L). For small problems and as the reference the
// landmark-eliminated path is tested against.

#include <vector>

#include <Eigen/Core>

#include "obslam/diagnostics/tom_rows.h"

namespace obslam {

class DenseTom final : public TomRows {
 public:
  explicit DenseTom(int num_landmarks) : num_landmarks_(num_landmarks) {}

  void AddVehicleRows(const MatrixX9d& A) override;
  void AddLandmarkRows(int landmark, const Matrix39d& A) override;

  int rows() const { return rows_; }
  int columns() const { return kVehicleErrorDim + 3 * num_landmarks_; }
  Eigen::MatrixXd Matrix() const;

 private:
  struct Block {
    MatrixX9d A;
    int landmark;  // -1 for vehicle rows.
  };
  int num_landmarks_;
  int rows_ = 0;
  std::vector<Block> blocks_;
};

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_DENSE_TOM_H_
