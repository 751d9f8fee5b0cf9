#include "obslam/core/pinhole_camera.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

struct NamedCamera {
  const char* name;
  PinholeCamera camera;
};

PinholeCamera Make(const PinholeIntrinsics& k, DistortionModel model, const std::vector<double>& c,
                   int width, int height, const Eigen::Matrix3d& C_bc = Eigen::Matrix3d::Identity(),
                   const Eigen::Vector3d& r_b = Eigen::Vector3d::Zero()) {
  StatusOr<LensDistortion> distortion = LensDistortion::Create(model, c);
  EXPECT_TRUE(distortion.ok());
  StatusOr<PinholeCamera> camera =
      PinholeCamera::Create(k, distortion.value(), width, height, C_bc, r_b);
  EXPECT_TRUE(camera.ok()) << camera.status().message();
  return camera.value();
}

// EuRoC cam0 and cam1 (sensor.yaml), TUM-VI cam0 (Kalibr, equidistant) and
// an undistorted wide camera.
std::vector<NamedCamera> Cameras() {
  return {
      {"euroc_cam0",
       Make({458.654, 457.296, 367.215, 248.375}, DistortionModel::kRadialTangential,
            {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752, 480)},
      {"euroc_cam1",
       Make({457.587, 456.134, 379.999, 255.238}, DistortionModel::kRadialTangential,
            {-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05}, 752, 480)},
      {"tumvi_cam0",
       Make({190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504},
            DistortionModel::kEquidistant,
            {0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202,
             0.00020293673591811182},
            512, 512)},
      {"ideal_wide", Make({300.0, 310.0, 319.5, 239.5}, DistortionModel::kNone, {}, 640, 480)},
  };
}

TEST(PinholeCamera, ProjectionJacobianMatchesCentralDifferences) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(0.3, 30.0);
  for (const NamedCamera& c : Cameras()) {
    SCOPED_TRACE(c.name);
    int checked = 0;
    while (checked < 100) {
      const double z = depth(rng);
      const Eigen::Vector3d p_c(u(rng) * z, u(rng) * z, z);
      Eigen::Vector2d uv;
      Eigen::Matrix<double, 2, 3> J;
      if (!c.camera.Project(p_c, &uv, &J) || !c.camera.InImage(uv)) continue;
      const Eigen::MatrixXd numeric = testing::NumericJacobian(
          [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
            Eigen::Vector2d q;
            EXPECT_TRUE(c.camera.Project(p, &q));
            return q;
          },
          p_c, 1e-6 * z);
      EXPECT_TRUE(testing::MatricesNear(J, numeric, 1e-6)) << "p_c = " << p_c.transpose();
      ++checked;
    }
  }
}

// Whether the pixel's ray is less than 90 degrees off the optical axis: for
// the equidistant model, whether its distorted radius is below theta_d(pi/2);
// every pixel of the radial-tangential cameras here.
bool InFrontHemisphere(const PinholeCamera& camera, const Eigen::Vector2d& uv) {
  if (camera.distortion().model() != DistortionModel::kEquidistant) return true;
  const PinholeIntrinsics& k = camera.intrinsics();
  const double radius = std::hypot((uv.x() - k.cu) / k.fu, (uv.y() - k.cv) / k.fv);
  const double t = M_PI / 2.0;
  double poly = 0.0;
  for (int i = 3; i >= 0; --i) poly = (poly + camera.distortion().coefficients()[i]) * t * t;
  return radius < t * (1.0 + poly) * (1.0 - 1e-9);
}

TEST(PinholeCamera, UnprojectThenProjectReturnsEveryPixelOfTheImage) {
  for (const NamedCamera& c : Cameras()) {
    SCOPED_TRACE(c.name);
    const PinholeCamera& camera = c.camera;
    double worst = 0.0;
    int pixels = 0;
    // Every 4th pixel and the outer edges of the border pixels.
    for (double v = -0.5; v <= camera.height() - 0.5; v += (v + 4.0 > camera.height() - 0.5 ? 0.5 : 4.0)) {
      for (double u = -0.5; u <= camera.width() - 0.5; u += (u + 4.0 > camera.width() - 0.5 ? 0.5 : 4.0)) {
        const Eigen::Vector2d uv(u, v);
        Eigen::Vector3d ray_c;
        if (!InFrontHemisphere(camera, uv)) {
          EXPECT_FALSE(camera.Unproject(uv, &ray_c)) << "pixel " << uv.transpose();
          continue;
        }
        ++pixels;
        ASSERT_TRUE(camera.Unproject(uv, &ray_c)) << "pixel " << uv.transpose();
        EXPECT_NEAR(ray_c.norm(), 1.0, 1e-15);
        EXPECT_GT(ray_c.z(), 0.0);
        // The ray at any depth projects back to the pixel.
        for (double depth : {0.5, 40.0}) {
          Eigen::Vector2d back;
          ASSERT_TRUE(camera.Project(depth * ray_c, &back)) << "pixel " << uv.transpose();
          worst = std::max(worst, (back - uv).norm());
        }
      }
    }
    EXPECT_LT(worst, 1e-8) << "worst round-trip error [px]";
    // Only the fisheye's corners see beyond 90 degrees.
    EXPECT_GT(pixels, (camera.distortion().model() == DistortionModel::kEquidistant ? 0.8 : 0.99) *
                          camera.width() * camera.height() / 16.0);
  }
}

TEST(PinholeCamera, PointsBehindOrBeyondTheLensDomainDoNotProject) {
  const PinholeCamera camera = Cameras()[0].camera;
  Eigen::Vector2d uv(-7.0, -7.0);
  EXPECT_FALSE(camera.Project({0.1, 0.2, -1.0}, &uv));
  EXPECT_FALSE(camera.Project({0.1, 0.2, 0.0}, &uv));
  EXPECT_EQ(uv, Eigen::Vector2d(-7.0, -7.0));  // untouched
  // EuRoC cam0's radial map is monotone at every radius; a strongly
  // barrel-distorted lens folds, and rays beyond the fold are refused.
  const PinholeCamera folding =
      Make({400.0, 400.0, 320.0, 240.0}, DistortionModel::kRadialTangential, {-0.5, 0.0, 0.0, 0.0}, 640, 480);
  EXPECT_TRUE(folding.Project({0.8, 0.0, 1.0}, &uv));
  EXPECT_FALSE(folding.Project({0.9, 0.0, 1.0}, &uv));
}

TEST(PinholeCamera, BodyVectorsMapThroughTheExtrinsic) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d C_bc = Exp(Eigen::Vector3d(n(rng), n(rng), n(rng)));
    const Eigen::Vector3d r_b(0.1 * n(rng), 0.1 * n(rng), 0.1 * n(rng));
    const PinholeCamera camera =
        Make({400.0, 400.0, 320.0, 240.0}, DistortionModel::kNone, {}, 640, 480, C_bc, r_b);
    const Eigen::Vector3d p_c(n(rng), n(rng), 3.0 + n(rng));
    // y_b = C_bc p_c + r_b (T_BS: camera to body).
    EXPECT_TRUE(testing::MatricesNear(camera.CameraFromBody(C_bc * p_c + r_b), p_c, 1e-14));
  }
}

TEST(PinholeCamera, ImageBoundsAreTheOuterEdgesOfTheBorderPixels) {
  const PinholeCamera camera = Cameras()[3].camera;  // 640 x 480
  EXPECT_TRUE(camera.InImage({-0.5, -0.5}));
  EXPECT_TRUE(camera.InImage({639.49, 479.49}));
  EXPECT_FALSE(camera.InImage({639.5, 10.0}));
  EXPECT_FALSE(camera.InImage({10.0, -0.51}));
  EXPECT_FALSE(camera.InImage({std::nan(""), 10.0}));
}

TEST(PinholeCamera, CreateChecksItsInvariants) {
  const LensDistortion none;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  struct Case {
    PinholeIntrinsics k;
    int width;
    int height;
    Eigen::Matrix3d C_bc;
    const char* field;
  };
  Eigen::Matrix3d reflection = I;
  reflection(2, 2) = -1.0;
  Eigen::Matrix3d sheared = I;
  sheared(0, 1) = 1e-4;
  const std::vector<Case> cases = {
      {{0.0, 400.0, 320.0, 240.0}, 640, 480, I, "intrinsics"},
      {{400.0, -1.0, 320.0, 240.0}, 640, 480, I, "intrinsics"},
      {{400.0, 400.0, std::nan(""), 240.0}, 640, 480, I, "intrinsics"},
      {{400.0, 400.0, 320.0, 240.0}, 0, 480, I, "resolution"},
      {{400.0, 400.0, 320.0, 240.0}, 640, 70000, I, "resolution"},
      {{400.0, 400.0, 320.0, 240.0}, 640, 480, reflection, "T_BS"},
      {{400.0, 400.0, 320.0, 240.0}, 640, 480, sheared, "T_BS"},
  };
  for (const Case& c : cases) {
    const StatusOr<PinholeCamera> camera = PinholeCamera::Create(c.k, none, c.width, c.height, c.C_bc, zero);
    ASSERT_FALSE(camera.ok()) << c.field;
    EXPECT_EQ(camera.status().message().rfind(std::string(c.field) + ": ", 0), 0u)
        << camera.status().message();
  }
  // Rounding in a file's rotation (here 1e-9) is accepted and removed.
  Eigen::Matrix3d rounded = Exp(Eigen::Vector3d(0.3, -0.2, 1.0));
  rounded(0, 0) += 1e-9;
  const StatusOr<PinholeCamera> camera =
      PinholeCamera::Create({400.0, 400.0, 320.0, 240.0}, none, 640, 480, rounded, zero);
  ASSERT_TRUE(camera.ok()) << camera.status().message();
  EXPECT_LT((camera.value().C_bc().transpose() * camera.value().C_bc() - I).norm(), 4e-15);
  EXPECT_LT((camera.value().C_bc() - rounded).norm(), 2e-9);
}

}  // namespace
}  // namespace obslam
