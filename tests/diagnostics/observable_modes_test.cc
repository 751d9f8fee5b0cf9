#include "obslam/diagnostics/observable_modes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "obslam/diagnostics/numerical_rank.h"

namespace obslam {
namespace {

TEST(ObservableModes, FullRankNamesEveryBlock) {
  StateLayout layout;
  layout.landmark_ids = {4};
  const ObservableModes m = NameObservableModes(layout, Eigen::MatrixXd(12, 0), {}, 12);
  EXPECT_EQ(m.named, std::vector<std::string>({"dp", "dv", "psi", "dm4"}));
  EXPECT_EQ(m.named_dimension, 12);
  EXPECT_EQ(m.unnamed_dimension, 0);
}

TEST(ObservableModes, TranslationsLeaveRelativePositions) {
  StateLayout layout;
  layout.landmark_ids = {1, 2};
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(15, 3);
  T.topRows<3>().setIdentity();
  T.block<3, 3>(9, 0).setIdentity();
  T.block<3, 3>(12, 0).setIdentity();
  const ObservableModes m = NameObservableModes(layout, OrthonormalBasis(T), {}, 12);
  EXPECT_EQ(m.named, std::vector<std::string>({"dv", "psi", "dp - dm2", "dm1 - dm2"}));
}

TEST(ObservableModes, YawCouplingIsNamedWithItsCoefficient) {
  // Null space: translations and the yaw direction with p0 = (0, 0, 100),
  // v0 = (0, 2, 0), one landmark at (10, 0, 0).
  StateLayout layout;
  layout.landmark_ids = {1};
  const Eigen::Vector3d u = Eigen::Vector3d::UnitZ();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(12, 4);
  N.topLeftCorner<3, 3>().setIdentity();
  N.block<3, 3>(9, 0).setIdentity();
  N.block<3, 1>(0, 3) = u.cross(Eigen::Vector3d(0, 0, 100));
  N.block<3, 1>(3, 3) = u.cross(Eigen::Vector3d(0, 2, 0));
  N.block<3, 1>(6, 3) = -u;
  N.block<3, 1>(9, 3) = u.cross(Eigen::Vector3d(10, 0, 0));
  const ObservableModes m = NameObservableModes(layout, OrthonormalBasis(N), {}, 8);
  // dv_x couples to psi_z through u x v0 = (-2, 0, 0): dv_x - 2 psi_z is invariant.
  const auto has = [&m](const std::string& name) {
    return std::find(m.named.begin(), m.named.end(), name) != m.named.end();
  };
  EXPECT_TRUE(has("dv_x - 2 psi_z")) << ::testing::PrintToString(m.named);
  EXPECT_TRUE(has("dv_y"));
  EXPECT_TRUE(has("dv_z"));
  EXPECT_TRUE(has("psi_x"));
  EXPECT_TRUE(has("psi_y"));
  EXPECT_TRUE(has("(dp - dm1)_z"));
  EXPECT_EQ(m.named_dimension, 8);
  EXPECT_EQ(m.unnamed_dimension, 0);
}

}  // namespace
}  // namespace obslam
