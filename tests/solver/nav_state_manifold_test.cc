#include "obslam/solver/nav_state_manifold.h"

#include <random>

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "obslam/solver/nav_state_block.h"
#include "test_utils.h"

namespace obslam {
namespace {

// Ceres' manifold invariant matchers (manifold_test_utils.h).
using namespace ceres;  // NOLINT(build/namespaces)

constexpr double kPi = 3.14159265358979323846;

Eigen::VectorXd RandomState(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  NavState x;
  x.p_n = {10 * g(rng), 10 * g(rng), 10 * g(rng)};
  x.v_n = {g(rng), g(rng), g(rng)};
  x.C_nb = Exp(Eigen::Vector3d(g(rng), g(rng), g(rng)));
  const NavStateBlock b = ToBlock(x);
  return Eigen::Map<const Eigen::VectorXd>(b.data(), 10);
}

Eigen::VectorXd Delta(std::mt19937& rng, int size, double angle) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::VectorXd d(size);
  for (int i = 0; i < size; ++i) d[i] = g(rng);
  if (size == 9) d.tail<3>() = angle * d.tail<3>().normalized();
  return d;
}

TEST(NavStateManifold, InvariantsHoldOverRandomStatesAndEdges) {
  std::mt19937 rng(1);
  const NavStateManifold manifold;
  for (double angle : {0.0, 1e-9, 1e-4, 0.5, 2.0, kPi - 1e-3}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd x = RandomState(rng);
      const Eigen::VectorXd delta = angle == 0.0 ? Eigen::VectorXd::Zero(9) : Delta(rng, 9, angle);
      Eigen::VectorXd y(10);
      ASSERT_TRUE(manifold.Plus(RandomState(rng).data(), Delta(rng, 9, 0.3).data(), y.data()));
      EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
    }
  }
}

TEST(NavStateManifold, PlusIsTheErrorStateConvention) {
  // Plus(x_hat, d) = x with p = p_hat + dp, v = v_hat + dv, C = Exp(-psi) C_hat.
  std::mt19937 rng(2);
  const NavStateManifold manifold;
  const Eigen::VectorXd x = RandomState(rng);
  Eigen::Matrix<double, 9, 1> d;
  d << 1, 2, 3, 0.1, 0.2, 0.3, 0.05, -0.02, 0.1;
  Eigen::VectorXd y(10);
  ASSERT_TRUE(manifold.Plus(x.data(), d.data(), y.data()));
  const NavState a = FromBlock(x.data());
  const NavState b = FromBlock(y.data());
  EXPECT_TRUE(testing::MatricesNear(b.p_n, a.p_n + d.head<3>(), 1e-15));
  EXPECT_TRUE(testing::MatricesNear(b.v_n, a.v_n + d.segment<3>(3), 1e-15));
  EXPECT_TRUE(testing::MatricesNear(b.C_nb, Exp(-Eigen::Vector3d(d.tail<3>())) * a.C_nb, 1e-14));
}

TEST(NavStateManifold, HeldDirectionsDoNotMove) {
  std::array<bool, 9> held{};
  held[0] = held[1] = held[2] = held[8] = true;  // dp and psi_z: the fixed gauge
  const NavStateManifold manifold(held);
  ASSERT_EQ(manifold.TangentSize(), 5);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd x = RandomState(rng);
    const Eigen::VectorXd delta = Delta(rng, 5, 0.0);
    Eigen::VectorXd y(10);  // reachable from x: held directions agree
    ASSERT_TRUE(manifold.Plus(x.data(), Delta(rng, 5, 0.0).data(), y.data()));
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, 1e-9);
    Eigen::VectorXd moved(10);
    ASSERT_TRUE(manifold.Plus(x.data(), delta.data(), moved.data()));
    EXPECT_EQ(moved.head<3>(), x.head<3>());
    // The attitude moves about horizontal axes only: psi_z of the move is 0.
    const Eigen::Vector3d psi = -Log(FromBlock(moved.data()).C_nb * FromBlock(x.data()).C_nb.transpose());
    EXPECT_NEAR(psi.z(), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace obslam
