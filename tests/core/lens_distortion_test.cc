#include "obslam/core/lens_distortion.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace obslam {
namespace {

// EuRoC cam0 (cam0_sensor.yaml) and TUM-VI cam0 (Kalibr equidistant) coefficients.
const std::vector<double> kEurocRadtan = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
const std::vector<double> kTumViEquidistant = {0.0034823894022493434, 0.0007150348452162257,
                                               -0.0020532361418706202, 0.00020293673591811182};

LensDistortion Make(DistortionModel model, const std::vector<double>& k) {
  StatusOr<LensDistortion> d = LensDistortion::Create(model, k);
  EXPECT_TRUE(d.ok()) << d.status().message();
  return d.value();
}

// The three models with realistic coefficients, and random ones of each kind.
std::vector<LensDistortion> Distortions() {
  std::vector<LensDistortion> out = {LensDistortion(),
                                     Make(DistortionModel::kRadialTangential, kEurocRadtan),
                                     Make(DistortionModel::kEquidistant, kTumViEquidistant)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> k(-0.3, 0.3);
  std::uniform_real_distribution<double> p(-0.01, 0.01);
  for (int i = 0; i < 6; ++i) {
    out.push_back(Make(DistortionModel::kRadialTangential, {k(rng), k(rng) * 0.3, p(rng), p(rng)}));
    out.push_back(Make(DistortionModel::kEquidistant,
                       {k(rng) * 0.1, k(rng) * 0.03, k(rng) * 0.01, k(rng) * 0.003}));
  }
  return out;
}

// Points in the domain: uniformly in the disc of radius min(1.2, 0.95 of the domain's edge).
std::vector<Eigen::Vector2d> DomainPoints(const LensDistortion& d, int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double radius = std::min(1.2, 0.95 * std::sqrt(d.max_radius_squared()));
  std::vector<Eigen::Vector2d> points;
  while (static_cast<int>(points.size()) < count) {
    const Eigen::Vector2d m(u(rng) * radius, u(rng) * radius);
    if (m.norm() <= radius && d.InDomain(m)) points.push_back(m);
  }
  return points;
}

TEST(LensDistortion, JacobianMatchesCentralDifferences) {
  for (const LensDistortion& d : Distortions()) {
    SCOPED_TRACE(ToString(d.model()));
    for (const Eigen::Vector2d& m : DomainPoints(d, 50, 3)) {
      Eigen::Matrix2d J;
      d.Distort(m, &J);
      const Eigen::MatrixXd numeric = testing::NumericJacobian(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return d.Distort(x); }, m);
      EXPECT_TRUE(testing::MatricesNear(J, numeric, 1e-8)) << "m = " << m.transpose();
    }
  }
}

TEST(LensDistortion, EquidistantSeriesNearTheAxisJoinsTheClosedForm) {
  // A large k1 makes the second-order term (k1 - 1/3) r^2 visible above rounding.
  const double k1 = 30.0;
  const LensDistortion d = Make(DistortionModel::kEquidistant, {k1, 0.0, 0.0, 0.0});
  // Either side of the radius where the evaluation switches to the series:
  // d = s m and dD/dm = s I + 2 (k1 - 1/3) m m^T, s = 1 + (k1 - 1/3) r^2, to O(r^4).
  for (double r : {0.99e-7, 1.01e-7}) {
    const Eigen::Vector2d m(r * 0.6, r * 0.8);
    Eigen::Matrix2d J;
    const Eigen::Vector2d distorted = d.Distort(m, &J);
    const double s = 1.0 + (k1 - 1.0 / 3.0) * r * r;
    EXPECT_NEAR(distorted.norm() / r, s, 1e-15);
    const Eigen::Matrix2d expected =
        s * Eigen::Matrix2d::Identity() + 2.0 * (k1 - 1.0 / 3.0) * m * m.transpose();
    EXPECT_TRUE(testing::MatricesNear(J, expected, 1e-15));
  }
  // At the axis itself: the identity.
  Eigen::Matrix2d J;
  EXPECT_EQ(d.Distort(Eigen::Vector2d::Zero(), &J), Eigen::Vector2d::Zero());
  EXPECT_TRUE(J.isIdentity(0.0));
}

TEST(LensDistortion, UndistortInvertsDistortOverTheDomain) {
  for (const LensDistortion& d : Distortions()) {
    SCOPED_TRACE(ToString(d.model()));
    for (const Eigen::Vector2d& m : DomainPoints(d, 200, 11)) {
      const Eigen::Vector2d distorted = d.Distort(m);
      Eigen::Vector2d back;
      ASSERT_TRUE(d.Undistort(distorted, &back)) << "m = " << m.transpose();
      EXPECT_LT((back - m).norm(), 1e-11 * std::max(1.0, m.norm())) << "m = " << m.transpose();
      EXPECT_LT((d.Distort(back) - distorted).norm(), 1e-13 * std::max(1.0, distorted.norm()));
    }
  }
}

TEST(LensDistortion, DomainEndsWhereTheRadialMapFolds) {
  // r (1 + k1 r^2) with k1 = -0.5 peaks at r^2 = 2/3, where d = r * 2/3.
  const LensDistortion d = Make(DistortionModel::kRadialTangential, {-0.5, 0.0, 0.0, 0.0});
  EXPECT_NEAR(d.max_radius_squared(), 2.0 / 3.0, 1e-15);
  const double edge = std::sqrt(2.0 / 3.0);
  EXPECT_TRUE(d.InDomain({0.999 * edge, 0.0}));
  EXPECT_FALSE(d.InDomain({1.001 * edge, 0.0}));
  // A point beyond the fold lands where a point inside does; Undistort
  // returns the one inside, the only one the camera can see without ambiguity.
  const Eigen::Vector2d outside(1.2, 0.0);
  const Eigen::Vector2d distorted = d.Distort(outside);
  Eigen::Vector2d inside;
  ASSERT_TRUE(d.Undistort(distorted, &inside));
  EXPECT_LT(inside.x(), edge);
  EXPECT_LT((d.Distort(inside) - distorted).norm(), 1e-13);
  // Distorted radii beyond the fold's peak have no preimage at all.
  EXPECT_FALSE(d.Undistort({edge * 2.0 / 3.0 + 1e-3, 0.0}, &inside));
}

TEST(LensDistortion, EquidistantDomainIsTheFrontHemisphereUnlessTheMapFolds) {
  const LensDistortion monotone = Make(DistortionModel::kEquidistant, kTumViEquidistant);
  EXPECT_TRUE(std::isinf(monotone.max_radius_squared()));
  EXPECT_TRUE(monotone.InDomain({30.0, 40.0}));  // 88.9 degrees off the axis
  // theta (1 - 0.5 theta^2): d theta_d / d theta = 1 - 1.5 theta^2 vanishes at theta^2 = 2/3.
  const LensDistortion folding = Make(DistortionModel::kEquidistant, {-0.5, 0.0, 0.0, 0.0});
  EXPECT_NEAR(std::atan(std::sqrt(folding.max_radius_squared())), std::sqrt(2.0 / 3.0), 1e-12);
}

TEST(LensDistortion, CreateRefusesWrongCoefficients) {
  EXPECT_FALSE(LensDistortion::Create(DistortionModel::kRadialTangential, {0.1, 0.2, 0.0}).ok());
  EXPECT_FALSE(LensDistortion::Create(DistortionModel::kNone, {0.1}).ok());
  const StatusOr<LensDistortion> nan =
      LensDistortion::Create(DistortionModel::kEquidistant, {0.0, std::nan(""), 0.0, 0.0});
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.status().message().find("coefficient 2"), std::string::npos);
}

TEST(LensDistortion, ModelNamesOfEurocKalibrAndOpenCv) {
  DistortionModel model = DistortionModel::kNone;
  for (const char* name : {"radial-tangential", "radtan", "plumb_bob"}) {
    ASSERT_TRUE(FromString(name, &model));
    EXPECT_EQ(model, DistortionModel::kRadialTangential);
  }
  for (const char* name : {"equidistant", "fisheye"}) {
    ASSERT_TRUE(FromString(name, &model));
    EXPECT_EQ(model, DistortionModel::kEquidistant);
  }
  for (DistortionModel m : {DistortionModel::kNone, DistortionModel::kRadialTangential,
                            DistortionModel::kEquidistant}) {
    ASSERT_TRUE(FromString(ToString(m), &model));
    EXPECT_EQ(model, m);
  }
  EXPECT_FALSE(FromString("fov", &model));
}

}  // namespace
}  // namespace obslam
