#ifndef OBSLAM_TESTS_SOLVER_COST_FUNCTION_CHECKER_H_
#define OBSLAM_TESTS_SOLVER_COST_FUNCTION_CHECKER_H_

// Checks a Ceres cost function's analytic Jacobians in tangent coordinates:
// J_analytic = jacobian * PlusJacobian against central differences of the
// residual through the manifold's Plus, r(Plus(x, +h e_i)) - r(Plus(x, -h e_i))
// over 2h; blocks of size 10 use the nav-state manifold, others are Euclidean.
// Prints both matrices and their difference on failure (test_utils.h).

#include <string>
#include <vector>

#include <ceres/cost_function.h>
#include <Eigen/Core>
#include <gtest/gtest.h>

#include "obslam/solver/nav_state_manifold.h"
#include "test_utils.h"

namespace obslam::testing {

inline void ExpectJacobiansMatchCentralDifferences(const ceres::CostFunction& cost, std::vector<double*> blocks,
                                                   double tolerance, const std::string& what, double h = 1e-6) {
  const NavStateManifold nav;
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  const int m = cost.num_residuals();
  const auto residual = [&](const std::vector<double*>& at) {
    Eigen::VectorXd r(m);
    std::vector<const double*> p(at.begin(), at.end());
    EXPECT_TRUE(cost.Evaluate(p.data(), r.data(), nullptr)) << what;
    return r;
  };
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(blocks.size());
  std::vector<double*> jac(blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    J[b].resize(m, sizes[b]);
    jac[b] = J[b].data();
  }
  Eigen::VectorXd r0(m);
  std::vector<const double*> p(blocks.begin(), blocks.end());
  ASSERT_TRUE(cost.Evaluate(p.data(), r0.data(), jac.data())) << what;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const bool is_nav = sizes[b] == 10;
    const int tangent = is_nav ? 9 : sizes[b];
    Eigen::MatrixXd analytic = J[b];
    if (is_nav) analytic = J[b] * NavStateManifold::FullPlusJacobian(blocks[b]);
    Eigen::MatrixXd numeric(m, tangent);
    for (int i = 0; i < tangent; ++i) {
      std::vector<double> plus(blocks[b], blocks[b] + sizes[b]), minus = plus;
      Eigen::VectorXd d = Eigen::VectorXd::Zero(tangent);
      d[i] = h;
      if (is_nav) {
        nav.Plus(blocks[b], d.data(), plus.data());
        d[i] = -h;
        nav.Plus(blocks[b], d.data(), minus.data());
      } else {
        plus[static_cast<std::size_t>(i)] += h;
        minus[static_cast<std::size_t>(i)] -= h;
      }
      std::vector<double*> at_plus = blocks, at_minus = blocks;
      at_plus[b] = plus.data();
      at_minus[b] = minus.data();
      numeric.col(i) = (residual(at_plus) - residual(at_minus)) / (2 * h);
    }
    EXPECT_TRUE(MatricesNear(analytic, numeric, tolerance)) << what << ", block " << b;
  }
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_SOLVER_COST_FUNCTION_CHECKER_H_
