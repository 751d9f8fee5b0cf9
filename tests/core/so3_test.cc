#include "obslam/core/so3.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_utils.h"

namespace obslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d RandomAxis(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(So3, SkewIsCrossProduct) {
  const Eigen::Vector3d w(0.3, -1.2, 2.0);
  const Eigen::Vector3d v(-0.7, 0.1, 0.4);
  EXPECT_TRUE(testing::MatricesNear(Skew(w) * v, w.cross(v), 1e-15));
  EXPECT_TRUE(testing::MatricesNear(Skew(w).transpose(), -Skew(w), 0.0));
}

TEST(So3, ExpMatchesAngleAxis) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(0.0, kPi);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d axis = RandomAxis(rng);
    const double a = angle(rng);
    EXPECT_TRUE(testing::MatricesNear(Exp(a * axis),
                                      Eigen::AngleAxisd(a, axis).toRotationMatrix(), 1e-14));
  }
}

TEST(So3, LogInvertsExpAtEdges) {
  std::mt19937 rng(2);
  for (double a : {0.0, 1e-12, 1e-8, 1e-5, 0.1, 1.0, 3.0, kPi - 1e-6, kPi - 1e-9}) {
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector3d phi = a * RandomAxis(rng);
      const Eigen::Vector3d back = Log(Exp(phi));
      EXPECT_LT((back - phi).norm(), 1e-9 * std::max(1.0, a) + 1e-15) << "angle " << a;
    }
  }
}

TEST(So3, LogAtPiReturnsAngleOfPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, -2).normalized();
  const Eigen::Vector3d phi = Log(Exp(kPi * axis));
  EXPECT_NEAR(phi.norm(), kPi, 1e-9);
  EXPECT_NEAR(std::abs(phi.normalized().dot(axis)), 1.0, 1e-9);
}

TEST(So3, ExpIsOrthonormal) {
  const Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.4, -2.0, 1.1));
  EXPECT_TRUE(testing::MatricesNear(R * R.transpose(), Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
}

TEST(So3, RightJacobianMatchesNumericDerivative) {
  // Exp(phi + d) = Exp(phi) Exp(Jr d): Jr = d Log(Exp(phi)^T Exp(phi + d)) / d d.
  for (const Eigen::Vector3d& phi :
       {Eigen::Vector3d(0.3, -0.2, 0.9), Eigen::Vector3d(1e-7, 0, 0), Eigen::Vector3d(2.0, 1.0, -0.5)}) {
    const auto f = [&phi](const Eigen::VectorXd& d) -> Eigen::VectorXd {
      return Log(Exp(phi).transpose() * Exp(phi + Eigen::Vector3d(d)));
    };
    const Eigen::MatrixXd J = testing::NumericJacobian(f, Eigen::Vector3d::Zero(), 1e-6);
    EXPECT_TRUE(testing::MatricesNear(RightJacobian(phi), J, 1e-8));
    EXPECT_TRUE(testing::MatricesNear(RightJacobianInverse(phi) * RightJacobian(phi),
                                      Eigen::Matrix3d::Identity(), 1e-12));
  }
}

TEST(So3, RpyRoundTripAndAxes) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d rpy(u(rng) * 3.0, u(rng) * 1.5, u(rng) * 3.0);
    EXPECT_LT((RpyFromRotation(RotationFromRpy(rpy)) - rpy).norm(), 1e-12);
  }
  // Yaw of 90 degrees turns body forward (x) to north (nav y).
  const Eigen::Matrix3d C = RotationFromRpy(Eigen::Vector3d(0, 0, kPi / 2));
  EXPECT_TRUE(testing::MatricesNear(C * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1e-15));
  // Positive pitch is a positive rotation about body y (left): it lowers the nose.
  const Eigen::Matrix3d P = RotationFromRpy(Eigen::Vector3d(0, 0.1, 0));
  EXPECT_LT((P * Eigen::Vector3d::UnitX()).z(), 0.0);
}

TEST(So3, RpyJacobianOfNavRotationMatchesNumericDerivative) {
  const Eigen::Vector3d rpy(0.3, -0.7, 2.5);
  const Eigen::Matrix3d C = RotationFromRpy(rpy);
  const Eigen::Matrix3d M = RpyJacobianOfNavRotation(rpy);
  constexpr double h = 1e-6;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = Eigen::Vector3d::Unit(i) * h;
    const Eigen::Vector3d numeric =
        (RpyFromRotation(Exp(d) * C) - RpyFromRotation(Exp(-d) * C)) / (2.0 * h);
    EXPECT_LT((numeric - M.col(i)).norm(), 1e-8) << i;
  }
  // Level attitude, yaw 0: the nav axes are the roll, pitch and yaw axes.
  EXPECT_LT((RpyJacobianOfNavRotation(Eigen::Vector3d::Zero()) - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(So3, OrthonormalizeRestoresRotation) {
  Eigen::Matrix3d R = Exp(Eigen::Vector3d(0.2, 0.3, -0.1));
  R(0, 1) += 1e-6;
  const Eigen::Matrix3d Q = Orthonormalize(R);
  EXPECT_TRUE(testing::MatricesNear(Q * Q.transpose(), Eigen::Matrix3d::Identity(), 1e-14));
  EXPECT_LT((Q - R).norm(), 1e-6);
}

}  // namespace
}  // namespace obslam
