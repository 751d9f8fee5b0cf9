#ifndef OBSLAM_CORE_LENS_DISTORTION_H_
#define OBSLAM_CORE_LENS_DISTORTION_H_

// Lens distortion of a pinhole camera: the map D from the ideal normalised
// image point m = (x/z, y/z) of a camera-frame point (x, y, z) to the
// distorted normalised point d, which the intrinsics then scale to pixels
// (pinhole_camera.h). Models and coefficients as EuRoC, Kalibr and OpenCV
// write them:
//
//   none:                D(m) = m.
//   radial-tangential    coefficients (k1, k2, p1, p2); r2 = x^2 + y^2,
//   (Kalibr "radtan"):     d_x = x (1 + k1 r2 + k2 r2^2) + 2 p1 x y + p2 (r2 + 2 x^2)
//                          d_y = y (1 + k1 r2 + k2 r2^2) + p1 (r2 + 2 y^2) + 2 p2 x y
//   equidistant          coefficients (k1, k2, k3, k4); r = |m|, theta = atan(r)
//   (Kannala-Brandt,       (the angle of the ray from the optical axis),
//   OpenCV fisheye):       theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8)
//                          d = (theta_d / r) m,  d = m at r = 0.
//
// Both models are polynomials in a radius that fold back on themselves beyond
// the radius where their radial derivative first vanishes — there, points far
// outside the field of view land inside the image. The domain of D is the
// disc inside that radius (r^2 < max_radius_squared(); for equidistant also
// theta < pi/2, points in front of the camera) on which the Jacobian's
// determinant is positive, so D is one-to-one on it and Undistort is its
// inverse. Fisheye rays beyond 90 degrees are outside this model's scope.
//
// Invariant: the coefficients are finite; a model has exactly its number of
// coefficients (0 or 4).

#include <array>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/status.h"

namespace obslam {

enum class DistortionModel { kNone, kRadialTangential, kEquidistant };

// "none", "radial-tangential", "equidistant" (EuRoC's and this program's names).
std::string ToString(DistortionModel model);
// Also accepts Kalibr's "radtan" and OpenCV's "fisheye" / "plumb_bob".
bool FromString(std::string_view text, DistortionModel* model);
// How many coefficients a model takes: 0 or 4.
int CoefficientCount(DistortionModel model);

class LensDistortion {
 public:
  LensDistortion() = default;  // No distortion.

  // Fails, naming the problem, for a wrong number of coefficients or a
  // non-finite one.
  static StatusOr<LensDistortion> Create(DistortionModel model, const std::vector<double>& coefficients);

  DistortionModel model() const { return model_; }
  const std::array<double, 4>& coefficients() const { return k_; }
  // Squared normalised radius of the edge of the domain (infinity when D is
  // monotone at every radius).
  double max_radius_squared() const { return max_radius_squared_; }

  // d = D(m); J = dD/dm if given. Defined at every m; meaningful in the domain.
  Eigen::Vector2d Distort(const Eigen::Vector2d& m, Eigen::Matrix2d* J = nullptr) const;

  // Whether m is in the domain of D (see above).
  bool InDomain(const Eigen::Vector2d& m) const;

  // The m in the domain with D(m) = d, to 1e-13 in d; false when there is none
  // (d outside the image of the domain) or Newton's method does not reach it.
  bool Undistort(const Eigen::Vector2d& d, Eigen::Vector2d* m) const;

 private:
  LensDistortion(DistortionModel model, const std::array<double, 4>& k);

  bool UndistortRadialTangential(const Eigen::Vector2d& d, Eigen::Vector2d* m) const;
  bool UndistortEquidistant(const Eigen::Vector2d& d, Eigen::Vector2d* m) const;

  DistortionModel model_ = DistortionModel::kNone;
  std::array<double, 4> k_ = {0.0, 0.0, 0.0, 0.0};
  double max_radius_squared_ = std::numeric_limits<double>::infinity();
  double max_theta_ = 0.0;  // equidistant: edge of the domain in theta, <= pi/2
};

}  // namespace obslam

#endif  // OBSLAM_CORE_LENS_DISTORTION_H_
