#include "obslam/core/camera_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "obslam/core/so3.h"
#include "test_utils.h"

namespace obslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(CameraModel, RangeBearingElevationDefinition) {
  const Eigen::Vector3d z = PredictMeasurement(CameraModel::kRangeBearingElevation, {3, 4, -12});
  EXPECT_NEAR(z[0], 13.0, 1e-12);
  EXPECT_NEAR(z[1], std::atan2(4.0, 3.0), 1e-15);
  EXPECT_NEAR(z[2], std::atan2(-12.0, 5.0), 1e-15);
}

TEST(CameraModel, BodyVectorInvertsMeasurement) {
  for (const Eigen::Vector3d& y : {Eigen::Vector3d(3, 4, -12), Eigen::Vector3d(-1, -0.1, 2),
                                   Eigen::Vector3d(-5, 1e-3, 0)}) {
    for (CameraModel m : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
      EXPECT_LT((BodyVectorFromMeasurement(m, PredictMeasurement(m, y)) - y).norm(), 1e-12);
    }
  }
}

TEST(CameraModel, BodyJacobianMatchesNumeric) {
  for (const Eigen::Vector3d& y : {Eigen::Vector3d(3, 4, -12), Eigen::Vector3d(-2, 0.5, 7)}) {
    Eigen::Matrix3d J;
    ASSERT_TRUE(MeasurementJacobianBody(CameraModel::kRangeBearingElevation, y, &J));
    const auto h = [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return PredictMeasurement(CameraModel::kRangeBearingElevation, v);
    };
    EXPECT_TRUE(testing::MatricesNear(J, testing::NumericJacobian(h, y), 1e-8));
  }
}

TEST(CameraModel, JacobianUndefinedOnTheBodyZAxis) {
  Eigen::Matrix3d J;
  EXPECT_FALSE(MeasurementJacobianBody(CameraModel::kRangeBearingElevation, {0, 0, -5}, &J));
  EXPECT_FALSE(MeasurementJacobianBody(CameraModel::kRangeBearingElevation, {0, 0, 0}, &J));
  EXPECT_TRUE(MeasurementJacobianBody(CameraModel::kRelativePosition, {0, 0, 0}, &J));
}

TEST(CameraModel, BearingResidualIsWrapped) {
  const Eigen::Vector3d a(10, kPi - 0.01, 0.2), b(10, -kPi + 0.01, 0.2);
  const Eigen::Vector3d e = MeasurementResidual(CameraModel::kRangeBearingElevation, a, b);
  EXPECT_NEAR(e[1], -0.02, 1e-12);
  EXPECT_NEAR(MeasurementResidual(CameraModel::kRelativePosition, a, b)[1], 2 * kPi - 0.02, 1e-12);
}

TEST(CameraModel, ErrorStateJacobianMatchesNumericThroughTheErrorState) {
  const Eigen::Vector3d p_hat(3, -2, 100), m_hat(10, 20, 0);
  const Eigen::Matrix3d C_hat = RotationFromRpy(Eigen::Vector3d(0.2, 0.1, -0.4));
  for (CameraModel model : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
    const auto z = [&](const Eigen::VectorXd& dx) -> Eigen::VectorXd {
      const Eigen::Vector3d p = p_hat + dx.segment<3>(kPos);
      const Eigen::Matrix3d C = Exp(-Eigen::Vector3d(dx.segment<3>(kAtt))) * C_hat;
      const Eigen::Vector3d m = m_hat + dx.segment<3>(9);
      return PredictMeasurement(model, C.transpose() * (m - p));
    };
    MeasurementJacobian H;
    ASSERT_TRUE(ErrorStateMeasurementJacobian(model, p_hat, C_hat, m_hat, AttitudeSign::kConsistent, &H));
    Eigen::MatrixXd analytic(3, 12);
    analytic << H.vehicle, H.landmark;
    EXPECT_TRUE(testing::MatricesNear(analytic, testing::NumericJacobian(z, Eigen::VectorXd::Zero(12)),
                                      1e-7))
        << ToString(model);
  }
}

TEST(CameraModel, PixelErrorStateJacobianMatchesNumericThroughTheErrorState) {
  // EuRoC cam0's intrinsics and distortion, mounted rotated and offset on
  // the body; both attitude signs (the paper's flips the psi columns).
  const LensDistortion distortion =
      LensDistortion::Create(DistortionModel::kRadialTangential, {-0.2834, 0.0740, 0.00019, 1.8e-05}).value();
  const Eigen::Matrix3d C_bc = RotationFromRpy(Eigen::Vector3d(-1.6, 0.05, 0.3));
  const PinholeCamera camera =
      PinholeCamera::Create({458.654, 457.296, 367.215, 248.375}, distortion, 752, 480, C_bc,
                            Eigen::Vector3d(0.07, -0.02, 0.01))
          .value();
  const Eigen::Vector3d p_hat(3, -2, 1);
  const Eigen::Matrix3d C_hat = RotationFromRpy(Eigen::Vector3d(0.2, 0.1, -0.4));
  // A landmark 4 m along the camera's axis, off to the side of the image.
  const Eigen::Vector3d m_hat =
      p_hat + C_hat * (camera.r_b() + camera.C_bc() * Eigen::Vector3d(1.2, -0.7, 4.0));
  for (AttitudeSign sign : {AttitudeSign::kConsistent, AttitudeSign::kPaper}) {
    const double s = sign == AttitudeSign::kConsistent ? 1.0 : -1.0;
    const auto uv = [&](const Eigen::VectorXd& dx) -> Eigen::VectorXd {
      const Eigen::Vector3d p = p_hat + dx.segment<3>(kPos);
      const Eigen::Matrix3d C = Exp(-s * Eigen::Vector3d(dx.segment<3>(kAtt))) * C_hat;
      const Eigen::Vector3d m = m_hat + dx.segment<3>(9);
      Eigen::Vector2d z;
      EXPECT_TRUE(camera.Project(camera.CameraFromBody(C.transpose() * (m - p)), &z));
      return z;
    };
    PixelJacobian H;
    ASSERT_TRUE(PixelErrorStateJacobian(camera, p_hat, C_hat, m_hat, sign, &H));
    Eigen::MatrixXd analytic(2, 12);
    analytic << H.vehicle, H.landmark;
    const Eigen::MatrixXd numeric = testing::NumericJacobian(uv, Eigen::VectorXd::Zero(12));
    EXPECT_TRUE(testing::MatricesNear(analytic, numeric, 1e-5 * numeric.cwiseAbs().maxCoeff()))
        << (sign == AttitudeSign::kConsistent ? "consistent" : "paper") << "\n" << analytic << "\n" << numeric;
  }
  // Behind the camera: no Jacobian.
  PixelJacobian H;
  const Eigen::Vector3d behind = p_hat + C_hat * (camera.r_b() - camera.C_bc() * Eigen::Vector3d(0, 0, 2));
  EXPECT_FALSE(PixelErrorStateJacobian(camera, p_hat, C_hat, behind, AttitudeSign::kConsistent, &H));
}

TEST(CameraModel, NamesRoundTrip) {
  for (CameraModel m : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation, CameraModel::kPinhole}) {
    CameraModel back;
    ASSERT_TRUE(FromString(ToString(m), &back));
    EXPECT_EQ(back, m);
  }
  CameraModel m;
  EXPECT_FALSE(FromString("fisheye", &m));
}

}  // namespace
}  // namespace obslam
