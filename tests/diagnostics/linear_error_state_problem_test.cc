// The paper's linear error-state model as a batch problem: its Jacobian's null
// space, restricted to (dX_0, dm), is the null space of the PWCS TOM.

#include "obslam/solver/linear_error_state_problem.h"

#include <gtest/gtest.h>

#include "obslam/diagnostics/jacobian_null_space.h"
#include "obslam/diagnostics/problem_jacobian.h"
#include "obslam/diagnostics/subspace.h"
#include "scenario_fixtures.h"

namespace obslam {
namespace {

Eigen::MatrixXd RestrictToFirstStateAndLandmarks(const Eigen::MatrixXd& N, const LinearErrorStateProblem& p) {
  Eigen::MatrixXd R(9 + 3 * p.num_landmarks(), N.cols());
  R.topRows(9) = N.topRows(9);
  R.bottomRows(3 * p.num_landmarks()) = N.bottomRows(3 * p.num_landmarks());
  return OrthonormalBasis(R);
}

TEST(LinearErrorStateProblem, NullSpaceIsThePwcsTomNullSpace) {
  for (const char* name : {"paper-case-1", "paper-case-2", "paper-case-3", "paper-case-4"}) {
    const testing::TomInputs in(LoadScenario(name).value());
    const RankResult tom = in.EliminatedPwcs();
    for (double period : {10.0, 1.0}) {
      std::unique_ptr<LinearErrorStateProblem> p = LinearErrorStateProblem::Build(in.pwcs, period);
      const ceres::CRSMatrix J = StackedJacobian(&p->problem(), p->parameter_blocks());
      const JacobianNullSpace n = ComputeJacobianNullSpace(J).value();
      const Eigen::MatrixXd N0 = RestrictToFirstStateAndLandmarks(n.basis, *p);
      EXPECT_EQ(n.nullity(), tom.nullity()) << name << " period " << period;
      EXPECT_EQ(N0.cols(), tom.nullity()) << name;
      EXPECT_LT(MaxPrincipalAngle(N0, tom.NullBasis()), 1e-8) << name << " period " << period;
    }
  }
}

TEST(LinearErrorStateProblem, TheFirstOrderPwcsTomIsADifferentSystem) {
  // The problem uses the exact transition; the paper's first-order TOM of a
  // flight whose specific force changes direction is not its null space in
  // general, but the translations are null in both.
  const testing::TomInputs in(LoadScenario("paper-case-2").value());
  std::unique_ptr<LinearErrorStateProblem> p = LinearErrorStateProblem::Build(in.pwcs, 5.0);
  const JacobianNullSpace n =
      ComputeJacobianNullSpace(StackedJacobian(&p->problem(), p->parameter_blocks())).value();
  const Eigen::MatrixXd N0 = RestrictToFirstStateAndLandmarks(n.basis, *p);
  ASSERT_EQ(N0.cols(), 3);
  // translation_x over (dX_0, dm_1, dm_2): dp = e_x, dm = e_x.
  Eigen::VectorXd tx = Eigen::VectorXd::Zero(15);
  tx[0] = tx[9] = tx[12] = 1.0;
  EXPECT_LT(AngleToSubspace(tx, N0), 1e-9);
}

}  // namespace
}  // namespace obslam
