#ifndef OBSLAM_CORE_PINHOLE_CAMERA_H_
#define OBSLAM_CORE_PINHOLE_CAMERA_H_

// A calibrated pinhole camera: its mounting on the body, its lens distortion
// and its intrinsics, as EuRoC's sensor.yaml and Kalibr's camchain describe
// them.
//
// Frames. The camera frame c (EuRoC's sensor frame S) has z along the optical
// axis, x to the right of the image and y down. The extrinsic T_BS maps camera
// coordinates to body coordinates,
//   y_b = C_bc p_c + r_b,
// with r_b the camera centre in the body frame [m]. A body-frame landmark
// vector y_b = C_nb^T (m_n - p_n) is seen at p_c = C_bc^T (y_b - r_b).
//
// Projection of p_c = (x, y, z), z > 0, to raw pixels:
//   m = (x / z, y / z),  d = D(m) (lens_distortion.h),
//   u = fu d_x + cu,  v = fv d_y + cv   [px],
// pixel coordinates of the raw (distorted) image with the origin at the centre
// of the top-left pixel, u to the right and v down (EuRoC, Kalibr, OpenCV).
// The image holds -0.5 <= u < width - 0.5 and -0.5 <= v < height - 0.5.
//
// Invariants (Create checks them): fu, fv > 0 and cu, cv finite; width and
// height in [1, 65536]; C_bc a rotation (orthonormal to 1e-6, det +1,
// re-orthonormalised unless orthonormal to 1e-14); r_b finite.

#include <Eigen/Core>

#include "obslam/core/lens_distortion.h"
#include "obslam/core/status.h"

namespace obslam {

struct PinholeIntrinsics {
  double fu = 0.0;  // focal lengths [px]
  double fv = 0.0;
  double cu = 0.0;  // principal point [px]
  double cv = 0.0;
};

class PinholeCamera {
 public:
  static constexpr int kMaxImageSide = 65536;

  // Fails with a message naming the offending field ("intrinsics", "resolution",
  // "T_BS") when an invariant does not hold.
  static StatusOr<PinholeCamera> Create(const PinholeIntrinsics& intrinsics,
                                        const LensDistortion& distortion, int width, int height,
                                        const Eigen::Matrix3d& C_bc, const Eigen::Vector3d& r_b);

  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }
  const LensDistortion& distortion() const { return distortion_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Matrix3d& C_bc() const { return C_bc_; }
  const Eigen::Vector3d& r_b() const { return r_b_; }

  // p_c = C_bc^T (y_b - r_b).
  Eigen::Vector3d CameraFromBody(const Eigen::Vector3d& y_b) const {
    return C_bc_.transpose() * (y_b - r_b_);
  }

  // The raw pixel of p_c and, if J is given, d(u, v)/d p_c. False (outputs
  // untouched) when p_c is not in front of the camera (z <= 0) or its ray is
  // outside the distortion model's domain; the pixel may be outside the image.
  bool Project(const Eigen::Vector3d& p_c, Eigen::Vector2d* uv,
               Eigen::Matrix<double, 2, 3>* J = nullptr) const;

  // The unit ray in the camera frame (z > 0) that projects to the raw pixel
  // uv; false when no ray in the domain does.
  bool Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* ray_c) const;

  bool InImage(const Eigen::Vector2d& uv) const;

 private:
  PinholeCamera() = default;

  PinholeIntrinsics intrinsics_;
  LensDistortion distortion_;
  int width_ = 0;
  int height_ = 0;
  Eigen::Matrix3d C_bc_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d r_b_ = Eigen::Vector3d::Zero();
};

}  // namespace obslam

#endif  // OBSLAM_CORE_PINHOLE_CAMERA_H_
