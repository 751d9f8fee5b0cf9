#ifndef OBSLAM_DIAGNOSTICS_TOM_ROWS_H_
#define OBSLAM_DIAGNOSTICS_TOM_ROWS_H_

// The rows of a total observability matrix (TOM) over the state
//   (x0, dm_1, ..., dm_L),  x0 the vehicle's error at t0: (dp, dv, psi) of
//   ins_error_model.h (V = 9), or with the constant bias errors (db_a, db_g)
//   of ins_bias_error_model.h (V = 15),
// come in three shapes:
//   vehicle rows   [A | 0 ... 0]            A: k x V (e.g. H F Phi, H F^2 Phi)
//   landmark rows  [A | 0 .. I_3 .. 0]      A: 3 x V, identity in landmark l's columns
//                  (the nav-frame relative-position measurement H Phi of landmark l)
//   bearing rows   M [A | 0 .. I_3 .. 0]    M: 2 x 3 of rank 2, A as above
// The bearing rows are a camera's: a pixel is a function of the direction of
// the landmark from the camera centre only, so its error-state Jacobian is
// J_pi C_cn (H Phi dx0 + dm_l) (pinhole_camera.h), and M = J_pi C_cn, or any
// M with the same null vector rho_n = m_l - (p + C_nb r_bc) (the ray from the
// camera centre), gives the same null space. A
// TomRows sink receives them one block at a time, so the generator of the
// rows (PWCS, time-varying) is written once and either assembled densely or
// reduced by eliminating the landmarks as the rows stream in.

#include <Eigen/Core>

#include "obslam/core/ins_bias_error_model.h"
#include "obslam/core/ins_error_model.h"

namespace obslam {

template <int kVehicleDim>
class BasicTomRows {
 public:
  static constexpr int kVehicleColumns = kVehicleDim;
  using VehicleRows = Eigen::Matrix<double, Eigen::Dynamic, kVehicleDim>;
  using LandmarkRows = Eigen::Matrix<double, 3, kVehicleDim>;
  using BearingProjection = Eigen::Matrix<double, 2, 3>;

  virtual ~BasicTomRows() = default;
  virtual void AddVehicleRows(const VehicleRows& A) = 0;
  virtual void AddLandmarkRows(int landmark, const LandmarkRows& A) = 0;
  virtual void AddBearingRows(int landmark, const BearingProjection& M, const LandmarkRows& A) = 0;
};

using TomRows = BasicTomRows<kVehicleErrorDim>;
using BiasedTomRows = BasicTomRows<kBiasedVehicleErrorDim>;
using MatrixX9d = TomRows::VehicleRows;

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_TOM_ROWS_H_
