#ifndef OBSLAM_CORE_CAMERA_CALIBRATION_H_
#define OBSLAM_CORE_CAMERA_CALIBRATION_H_

// Camera calibrations in the files users already have, read into a
// PinholeCamera (pinhole_camera.h: frames, pixel convention).
//
// EuRoC sensor.yaml, one camera per file (the "%YAML:1.0" first line of
// OpenCV-style files is accepted):
//   sensor_type: camera                          (optional; if given, camera)
//   T_BS: {cols: 4, rows: 4, data: [16 numbers]} camera to body, row-major
//   resolution: [width, height]
//   camera_model: pinhole
//   intrinsics: [fu, fv, cu, cv]
//   distortion_model: radial-tangential | equidistant | none   (lens_distortion.h)
//   distortion_coefficients: [k1, k2, p1, p2] | [k1, k2, k3, k4] | []
// Kalibr camchain (camchain-imucam.yaml), one entry cam0, cam1, ... per camera:
//   camera_model: pinhole, intrinsics, resolution, distortion_model (radtan |
//   equidistant | none), distortion_coeffs, and T_cam_imu: 4 rows of 4 numbers
//   mapping IMU to camera coordinates. The body frame is the IMU's, so
//   T_BS = T_cam_imu^-1. A camera-only camchain (no T_cam_imu) is refused: it
//   does not say where the camera sits on the body.
// Keys these programs write that obslam does not use (rate_hz, comment,
// rostopic, cam_overlaps, T_cn_cnm1, timeshift_cam_imu, ...) are ignored. The
// bottom row of a 4x4 transform must be (0, 0, 0, 1) to 1e-9.
//
// Errors name the file, line and field:
//   "cam0_sensor.yaml:21:13: intrinsics: expected a list of 4 numbers, got a map"

#include <string>

#include "obslam/core/pinhole_camera.h"
#include "obslam/core/status.h"

namespace obslam {

StatusOr<PinholeCamera> ReadEurocCameraYaml(const std::string& path);

// `camera`: the entry of the camchain, e.g. "cam0".
StatusOr<PinholeCamera> ReadKalibrCamera(const std::string& path, const std::string& camera);

// Writes `camera` as an EuRoC sensor.yaml (with rate_hz), every number in the
// shortest text that reads back to the same double; the file is replaced
// atomically. ReadEurocCameraYaml reads back the same camera.
Status WriteEurocCameraYaml(const std::string& path, const PinholeCamera& camera, double rate_hz);

}  // namespace obslam

#endif  // OBSLAM_CORE_CAMERA_CALIBRATION_H_
