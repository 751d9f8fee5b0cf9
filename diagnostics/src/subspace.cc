#include "obslam/diagnostics/subspace.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace obslam {

Eigen::VectorXd PrincipalAngles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  // Put the smaller subspace in `small`: its angles to the larger one.
  const bool a_small = A.cols() <= B.cols();
  const Eigen::MatrixXd& small = a_small ? A : B;
  const Eigen::MatrixXd& large = a_small ? B : A;
  if (small.cols() == 0) return Eigen::VectorXd(0);
  const Eigen::MatrixXd residual = small - large * (large.transpose() * small);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(residual);
  Eigen::VectorXd sines = svd.singularValues();  // descending
  const Eigen::Index k = small.cols();
  Eigen::VectorXd angles(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double s = i < sines.size() ? sines[i] : 0.0;
    angles[k - 1 - i] = std::asin(std::min(1.0, s));
  }
  return angles;
}

double MaxPrincipalAngle(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::VectorXd angles = PrincipalAngles(A, B);
  return angles.size() == 0 ? 0.0 : angles.maxCoeff();
}

double AngleToSubspace(const Eigen::VectorXd& d, const Eigen::MatrixXd& N) {
  const double norm = d.norm();
  if (!(norm > 0.0)) return 0.0;
  const Eigen::VectorXd residual = N.cols() == 0 ? d : Eigen::VectorXd(d - N * (N.transpose() * d));
  return std::asin(std::min(1.0, residual.norm() / norm));
}

}  // namespace obslam
