#include "obslam/core/pinhole_camera.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/LU>

#include "obslam/core/so3.h"

namespace obslam {

namespace {
constexpr double kRotationTolerance = 1e-6;
constexpr double kRoundingTolerance = 1e-14;

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}
}  // namespace

StatusOr<PinholeCamera> PinholeCamera::Create(const PinholeIntrinsics& intrinsics,
                                              const LensDistortion& distortion, int width,
                                              int height, const Eigen::Matrix3d& C_bc,
                                              const Eigen::Vector3d& r_b) {
  if (!(std::isfinite(intrinsics.fu) && intrinsics.fu > 0.0 && std::isfinite(intrinsics.fv) &&
        intrinsics.fv > 0.0)) {
    return Status::Error("intrinsics: the focal lengths fu, fv must be positive and finite");
  }
  if (!std::isfinite(intrinsics.cu) || !std::isfinite(intrinsics.cv)) {
    return Status::Error("intrinsics: the principal point cu, cv must be finite");
  }
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide) {
    return Status::Error("resolution: width and height must be in [1, " +
                         std::to_string(kMaxImageSide) + "], got [" + std::to_string(width) +
                         ", " + std::to_string(height) + "]");
  }
  if (!C_bc.allFinite() || !r_b.allFinite()) return Status::Error("T_BS: entries must be finite");
  const double orthonormality = (C_bc.transpose() * C_bc - Eigen::Matrix3d::Identity()).norm();
  if (!(orthonormality <= kRotationTolerance) || !(C_bc.determinant() > 0.0)) {
    return Status::Error("T_BS: the rotation block is not a rotation (|C^T C - I| = " +
                         Number(orthonormality) + ", det = " + Number(C_bc.determinant()) +
                         "); a camera-to-body transform is [C r; 0 0 0 1] with C orthonormal, det +1");
  }
  PinholeCamera camera;
  camera.intrinsics_ = intrinsics;
  camera.distortion_ = distortion;
  camera.width_ = width;
  camera.height_ = height;
  // A rotation orthonormal to rounding is kept as it is, so that a written
  // calibration reads back bit for bit; larger errors (a file's 9-digit
  // values) are removed.
  camera.C_bc_ = orthonormality <= kRoundingTolerance ? C_bc : Orthonormalize(C_bc);
  camera.r_b_ = r_b;
  return camera;
}

bool PinholeCamera::Project(const Eigen::Vector3d& p_c, Eigen::Vector2d* uv,
                            Eigen::Matrix<double, 2, 3>* J) const {
  if (!p_c.allFinite() || !(p_c.z() > 0.0)) return false;
  const double inv_z = 1.0 / p_c.z();
  const Eigen::Vector2d m(p_c.x() * inv_z, p_c.y() * inv_z);
  if (!distortion_.InDomain(m)) return false;
  Eigen::Matrix2d D_m;
  const Eigen::Vector2d d = distortion_.Distort(m, J != nullptr ? &D_m : nullptr);
  *uv = {intrinsics_.fu * d.x() + intrinsics_.cu, intrinsics_.fv * d.y() + intrinsics_.cv};
  if (J != nullptr) {
    // dm/dp_c = (1/z) [I, -m].
    Eigen::Matrix<double, 2, 3> m_p;
    m_p << inv_z, 0.0, -m.x() * inv_z, 0.0, inv_z, -m.y() * inv_z;
    *J = Eigen::Vector2d(intrinsics_.fu, intrinsics_.fv).asDiagonal() * D_m * m_p;
  }
  return true;
}

bool PinholeCamera::Unproject(const Eigen::Vector2d& uv, Eigen::Vector3d* ray_c) const {
  const Eigen::Vector2d d((uv.x() - intrinsics_.cu) / intrinsics_.fu,
                          (uv.y() - intrinsics_.cv) / intrinsics_.fv);
  Eigen::Vector2d m;
  if (!distortion_.Undistort(d, &m)) return false;
  *ray_c = Eigen::Vector3d(m.x(), m.y(), 1.0).normalized();
  return true;
}

bool PinholeCamera::InImage(const Eigen::Vector2d& uv) const {
  return uv.x() >= -0.5 && uv.x() < width_ - 0.5 && uv.y() >= -0.5 && uv.y() < height_ - 0.5;
}

}  // namespace obslam
