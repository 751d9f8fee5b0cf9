// The map of the EKF's start to the alignment's unknowns at r
// (filter_alignment.h), its Jacobian against central differences.

#include "filter_alignment.h"

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam::internal {
namespace {

TEST(AlignmentUnknownsAtR, TheJacobianMatchesCentralDifferences) {
  NavState x;
  x.p_n << 1.0, -2.0, 3.0;
  x.v_n << 1.5, -0.4, 0.2;
  x.C_nb = Exp(Eigen::Vector3d(0.3, -0.2, 1.1));
  WindowDeltas to_r;
  to_r.deltas.R = Exp(Eigen::Vector3d(0.05, 0.02, -0.08));
  to_r.deltas.v << 0.2, -0.1, 0.05;
  to_r.deltas.p << 0.01, 0.004, -0.002;
  to_r.deltas.T = 0.07;
  to_r.bias_jacobian = Eigen::Matrix<double, 9, 6>::Random();
  to_r.linearized_at << 0.01, 0.0, -0.02, 0.001, 0.0, 0.002;
  Eigen::Matrix<double, 6, 1> db;
  db << 0.05, -0.03, 0.02, 0.004, -0.002, 0.003;
  const Eigen::Vector3d g_n(0.0, 0.0, -9.81);

  const AlignmentUnknowns f = AlignmentUnknownsAtR(x, to_r, db, g_n);
  // x (+) dx = (p + dp, v + dv, Exp(-psi) C), db additively.
  const auto at = [&](const Eigen::Matrix<double, 15, 1>& dz) {
    NavState y = x;
    y.p_n += dz.segment<3>(0);
    y.v_n += dz.segment<3>(3);
    y.C_nb = Exp(-Eigen::Vector3d(dz.segment<3>(6))) * x.C_nb;
    return AlignmentUnknownsAtR(y, to_r, db + dz.tail<6>(), g_n).ab;
  };
  Eigen::Matrix<double, 6, 15> numeric;
  const double h = 1e-6;
  for (int i = 0; i < 15; ++i) {
    Eigen::Matrix<double, 15, 1> dz = Eigen::Matrix<double, 15, 1>::Zero();
    dz[i] = h;
    numeric.col(i) = (at(dz) - at(-dz)) / (2.0 * h);
  }
  EXPECT_TRUE(testing::MatricesNear(f.J, numeric, 1e-6)) << "analytic\n" << f.J << "\nnumeric\n" << numeric;
  // The body velocity and gravity at r.
  const Eigen::Matrix3d C_r = x.C_nb * to_r.Corrected(db).R;
  EXPECT_NEAR(f.ab.tail<3>().norm(), 9.81, 1e-12);
  EXPECT_TRUE(testing::MatricesNear(Eigen::Vector3d(C_r * f.ab.tail<3>()), g_n, 1e-12));
}

}  // namespace
}  // namespace obslam::internal
