#include "obslam/core/ins_error_model.h"

#include <random>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "obslam/core/segments_trajectory.h"
#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

TEST(InsErrorModel, DynamicsIsNilpotentOfOrderThree) {
  const Matrix9d F = ErrorDynamics(Eigen::Vector3d(0.3, -0.1, 9.81));
  EXPECT_GT((F * F).norm(), 1.0);
  EXPECT_EQ((F * F * F).norm(), 0.0);
}

TEST(InsErrorModel, ExactTransitionEqualsMatrixExponential) {
  const Eigen::Vector3d f(0.1, 0.0, 9.81);
  for (double dt : {0.01, 1.0, 50.0}) {
    const Matrix9d F = ErrorDynamics(f);
    const Matrix9d expm = (F * dt).exp();
    EXPECT_TRUE(testing::MatricesNear(ErrorTransition(f, dt, TransitionOrder::kExact), expm, 1e-12))
        << "dt = " << dt;
    // The first-order form drops F^2 dt^2 / 2, the [f x] dt^2 / 2 block of dp/psi.
    const Matrix9d first = ErrorTransition(f, dt, TransitionOrder::kFirstOrder);
    EXPECT_TRUE(testing::MatricesNear(first, Matrix9d::Identity() + F * dt, 0.0));
    EXPECT_GT((first - expm).norm(), 0.1 * dt * dt);
  }
}

TEST(InsErrorModel, TransitionAlongTrajectoryIsProductOfSegmentTransitions) {
  NavState x0;
  x0.p_n = Eigen::Vector3d(1, 2, 100);
  x0.v_n = Eigen::Vector3d(0.5, 0.1, -0.2);
  const Eigen::Vector3d g = GravityNav(9.81);
  const std::vector<SpecificForceSegment> segs = {{3.0, {0.2, 0, 9.81}},
                                                  {2.0, {0, -0.4, 9.7}},
                                                  {4.0, {1.0, 0.3, 10.0}}};
  const SegmentsTrajectory traj(x0, segs, g);
  Matrix9d product = Matrix9d::Identity();
  for (const auto& s : segs) product = ErrorTransition(s.f_n, s.duration_s, TransitionOrder::kExact) * product;
  const NavState x = traj.Sample(traj.end_ns()).state;
  EXPECT_TRUE(testing::MatricesNear(ErrorTransitionAlong(x0.p_n, x0.v_n, x.p_n, x.v_n, 9.0, g),
                                    product, 1e-10));
}

TEST(InsErrorModel, ErrorStateDynamicsMatchPerturbedTrajectories) {
  // Propagate a true and an estimated vehicle with the same body specific
  // force; their errors must follow dx(t) = Phi dx(0) to first order.
  const Eigen::Vector3d g = GravityNav(9.81);
  const Eigen::Vector3d f_b(0.3, -0.2, 9.9);
  const Eigen::Matrix3d C_hat = RotationFromRpy(Eigen::Vector3d(0.1, -0.05, 0.7));
  Eigen::Matrix<double, 9, 1> dx0;
  dx0 << 1e-4, -2e-4, 3e-4, 1e-4, 2e-4, -1e-4, 2e-5, -1e-5, 3e-5;
  const Eigen::Matrix3d C = Exp(-Eigen::Vector3d(dx0.tail<3>())) * C_hat;  // C = Exp(-psi) C_hat
  const Eigen::Vector3d p_hat(0, 0, 10), v_hat(1, 0, 0);
  const double t = 2.0;
  const auto propagate = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                             const Eigen::Matrix3d& Cnb, Eigen::Vector3d* p_t, Eigen::Vector3d* v_t) {
    const Eigen::Vector3d a = Cnb * f_b + g;
    *p_t = p + v * t + 0.5 * a * t * t;
    *v_t = v + a * t;
  };
  Eigen::Vector3d p_t, v_t, ph_t, vh_t;
  propagate(p_hat + dx0.head<3>(), v_hat + dx0.segment<3>(3), C, &p_t, &v_t);
  propagate(p_hat, v_hat, C_hat, &ph_t, &vh_t);
  const Matrix9d Phi = ErrorTransition(C_hat * f_b, t, TransitionOrder::kExact);
  const Eigen::Matrix<double, 9, 1> predicted = Phi * dx0;
  EXPECT_LT((Eigen::Vector3d(p_t - ph_t) - predicted.head<3>()).norm(), 1e-7);
  EXPECT_LT((Eigen::Vector3d(v_t - vh_t) - predicted.segment<3>(3)).norm(), 1e-7);
}

TEST(InsErrorModel, RelativePositionJacobianHasConsistentSign) {
  // Nav-frame residual C_hat z - (m_hat - p_hat) with z = C^T (m - p), as a
  // function of the error state (dp, dv, psi, dm); its Jacobian at 0 is H.
  const Eigen::Vector3d p_hat(3, -2, 100), m_hat(10, 20, 0);
  const Eigen::Matrix3d C_hat = RotationFromRpy(Eigen::Vector3d(0.2, 0.1, -0.4));
  const auto residual = [&](const Eigen::VectorXd& dx) -> Eigen::VectorXd {
    const Eigen::Vector3d p = p_hat + dx.segment<3>(kPos);
    const Eigen::Matrix3d C = Exp(-Eigen::Vector3d(dx.segment<3>(kAtt))) * C_hat;
    const Eigen::Vector3d m = m_hat + dx.segment<3>(9);
    const Eigen::Vector3d z = C.transpose() * (m - p);
    return C_hat * z - (m_hat - p_hat);
  };
  const Eigen::MatrixXd J = testing::NumericJacobian(residual, Eigen::VectorXd::Zero(12), 1e-6);
  Eigen::MatrixXd H(3, 12);
  H << RelativePositionJacobianVehicle(m_hat - p_hat, AttitudeSign::kConsistent),
      Eigen::Matrix3d::Identity();
  EXPECT_TRUE(testing::MatricesNear(H, J, 1e-6));
  // The paper's sign is the opposite attitude block.
  Eigen::MatrixXd H_paper(3, 12);
  H_paper << RelativePositionJacobianVehicle(m_hat - p_hat, AttitudeSign::kPaper),
      Eigen::Matrix3d::Identity();
  EXPECT_FALSE(testing::MatricesNear(H_paper, J, 1e-3));
  EXPECT_TRUE(testing::MatricesNear(H_paper.middleCols<3>(kAtt), -J.middleCols(kAtt, 3), 1e-6));
}

TEST(InsErrorModel, EnumNamesRoundTrip) {
  for (AttitudeSign s : {AttitudeSign::kConsistent, AttitudeSign::kPaper}) {
    AttitudeSign back;
    ASSERT_TRUE(FromString(ToString(s), &back));
    EXPECT_EQ(back, s);
  }
  for (TransitionOrder o : {TransitionOrder::kExact, TransitionOrder::kFirstOrder}) {
    TransitionOrder back;
    ASSERT_TRUE(FromString(ToString(o), &back));
    EXPECT_EQ(back, o);
  }
  AttitudeSign s;
  EXPECT_FALSE(FromString("Paper", &s));
}

}  // namespace
}  // namespace obslam
