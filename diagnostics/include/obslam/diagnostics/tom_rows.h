#ifndef OBSLAM_DIAGNOSTICS_TOM_ROWS_H_
#define OBSLAM_DIAGNOSTICS_TOM_ROWS_H_

// The rows of a total observability matrix (TOM) over the state
//   (x0, dm_1, ..., dm_L),  x0 = (dp, dv, psi) of the vehicle at t0,
// come in two shapes:
//   vehicle rows   [A | 0 ... 0]            A: k x 9 (e.g. H F Phi, H F^2 Phi)
//   landmark rows  [A | 0 .. I_3 .. 0]      A: 3 x 9, identity in landmark l's columns
// (the nav-frame relative-position measurement H Phi of landmark l). A
// TomRows sink receives them one block at a time, so the generator of the
// rows (PWCS, time-varying) is written once and either assembled densely or
// reduced by eliminating the landmarks as the rows stream in.

#include <Eigen/Core>

#include "obslam/core/ins_error_model.h"

namespace obslam {

using MatrixX9d = Eigen::Matrix<double, Eigen::Dynamic, 9>;

class TomRows {
 public:
  virtual ~TomRows() = default;
  virtual void AddVehicleRows(const MatrixX9d& A) = 0;
  virtual void AddLandmarkRows(int landmark, const Matrix39d& A) = 0;
};

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_TOM_ROWS_H_
