#include "obslam/diagnostics/subspace.h"

#include <cmath>

#include <gtest/gtest.h>

namespace obslam {
namespace {

Eigen::MatrixXd Plane(double theta) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(4, 2);
  B(0, 0) = 1.0;
  B(1, 1) = std::cos(theta);
  B(2, 1) = std::sin(theta);
  return B;
}

TEST(Subspace, PrincipalAnglesOfRotatedPlanes) {
  for (double theta : {0.3, 1.2, 1e-10, 1e-5}) {
    const Eigen::VectorXd angles = PrincipalAngles(Plane(0.0), Plane(theta));
    ASSERT_EQ(angles.size(), 2);
    EXPECT_NEAR(angles[0], 0.0, 1e-15);
    EXPECT_NEAR(angles[1], theta, 1e-12 * theta + 1e-16);
    EXPECT_NEAR(MaxPrincipalAngle(Plane(theta), Plane(0.0)), theta, 1e-12 * theta + 1e-16);
  }
}

TEST(Subspace, SmallerSubspaceAgainstLarger) {
  Eigen::MatrixXd line = Eigen::MatrixXd::Zero(4, 1);
  line(2, 0) = 1.0;
  const Eigen::VectorXd angles = PrincipalAngles(line, Plane(0.4));
  ASSERT_EQ(angles.size(), 1);
  EXPECT_NEAR(angles[0], 1.5707963267948966 - 0.4, 1e-12);
  EXPECT_EQ(MaxPrincipalAngle(Eigen::MatrixXd(4, 0), Plane(0.4)), 0.0);
}

TEST(Subspace, AngleOfVectorToSubspace) {
  Eigen::VectorXd d(4);
  d << 1, 1, 0, 0;
  EXPECT_NEAR(AngleToSubspace(d, Plane(0.0)), 0.0, 1e-15);
  d << 0, 0, 1, 1;
  EXPECT_NEAR(AngleToSubspace(d, Plane(0.0)), 1.5707963267948966, 1e-12);
  d << 0, 0, 1, 0;
  EXPECT_NEAR(AngleToSubspace(d, Plane(0.5)), 1.5707963267948966 - 0.5, 1e-12);
}

}  // namespace
}  // namespace obslam
