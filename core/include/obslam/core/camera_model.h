#ifndef OBSLAM_CORE_CAMERA_MODEL_H_
#define OBSLAM_CORE_CAMERA_MODEL_H_

// Landmark sensors: what a measurement is as a function of the body-frame
// landmark vector y_b = C_nb^T (m_n - p_n).
//
//   relative_position:        z = y_b  [m]
//   range_bearing_elevation:  z = (rho, beta, eps) with
//       rho  = |y_b|                               [m]
//       beta = atan2(y_b.y, y_b.x)                 [rad], in (-pi, pi]
//       eps  = atan2(y_b.z, sqrt(y_b.x^2 + y_b.y^2)) [rad], in [-pi/2, pi/2]
// The bearing is undefined on the body z axis (straight above or below); the
// Jacobian there is reported as singular rather than evaluated.
//
//   pinhole: z = raw pixel (u, v) of a calibrated camera (pinhole_camera.h),
//       2 numbers per camera, kept as PixelObservation (pixel_observation.h).
// The functions below but the last are those of the 3-vector sensors; they
// must not be called with kPinhole.

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/pinhole_camera.h"

namespace obslam {

enum class CameraModel { kRelativePosition, kRangeBearingElevation, kPinhole };
std::string ToString(CameraModel model);
bool FromString(std::string_view text, CameraModel* model);

// z = h(y_b).
Eigen::Vector3d PredictMeasurement(CameraModel model, const Eigen::Vector3d& y_b);

// Measurement residual z_measured - z_predicted, with the bearing difference
// wrapped to (-pi, pi].
Eigen::Vector3d MeasurementResidual(CameraModel model, const Eigen::Vector3d& z_measured,
                                    const Eigen::Vector3d& z_predicted);

// dh/dy_b. Returns false (and leaves J untouched) where h is not
// differentiable: y_b = 0, or, for range_bearing_elevation, a horizontal
// distance below 1e-9 of the range.
bool MeasurementJacobianBody(CameraModel model, const Eigen::Vector3d& y_b, Eigen::Matrix3d* J);

// Body-frame vector of a measurement (inverse of h).
Eigen::Vector3d BodyVectorFromMeasurement(CameraModel model, const Eigen::Vector3d& z);

// Jacobian of the measurement with respect to the error state at the estimate
// (p_n, C_nb, m_n): dz = H_vehicle [dp; dv; psi] + H_landmark dm, with
//   H = J_h(y_b) C_nb^T [-I, 0, -/+[r x] | I],  r = m_n - p_n.
struct MeasurementJacobian {
  Matrix39d vehicle;
  Eigen::Matrix3d landmark;
};
bool ErrorStateMeasurementJacobian(CameraModel model, const Eigen::Vector3d& p_n,
                                   const Eigen::Matrix3d& C_nb, const Eigen::Vector3d& m_n,
                                   AttitudeSign sign, MeasurementJacobian* H);

// The same for a pixel of a pinhole camera (pinhole_camera.h),
// uv = pi(C_bc^T (C_nb^T (m_n - p_n) - r_b)):
//   H = J_pi C_bc^T C_nb^T [-I, 0, -/+[r x] | I],  J_pi = d pi / d p_c.
// False (H untouched) where the projection is undefined (behind the camera,
// outside the distortion's domain).
struct PixelJacobian {
  Eigen::Matrix<double, 2, 9> vehicle;
  Eigen::Matrix<double, 2, 3> landmark;
};
bool PixelErrorStateJacobian(const PinholeCamera& camera, const Eigen::Vector3d& p_n, const Eigen::Matrix3d& C_nb,
                             const Eigen::Vector3d& m_n, AttitudeSign sign, PixelJacobian* H);

}  // namespace obslam

#endif  // OBSLAM_CORE_CAMERA_MODEL_H_
