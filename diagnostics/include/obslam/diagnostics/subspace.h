#ifndef OBSLAM_DIAGNOSTICS_SUBSPACE_H_
#define OBSLAM_DIAGNOSTICS_SUBSPACE_H_

// Comparison of linear subspaces given by orthonormal bases.
//
// Principal angles between span(A) and span(B), both orthonormal: theta_i =
// acos(sigma_i(A^T B)); computed from the sines (the singular values of
// (I - A A^T) B) for accuracy at small angles. When the dimensions differ,
// the angles are those of the smaller subspace against the larger one.

#include <Eigen/Core>

namespace obslam {

// Angles in radians, ascending, min(dim A, dim B) of them.
Eigen::VectorXd PrincipalAngles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// Largest principal angle, 0 when either subspace is empty.
double MaxPrincipalAngle(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

// Angle between vector d and span(N) (N orthonormal): asin(|d - N N^T d| / |d|).
double AngleToSubspace(const Eigen::VectorXd& d, const Eigen::MatrixXd& N);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_SUBSPACE_H_
