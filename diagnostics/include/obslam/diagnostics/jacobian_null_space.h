#ifndef OBSLAM_DIAGNOSTICS_JACOBIAN_NULL_SPACE_H_
#define OBSLAM_DIAGNOSTICS_JACOBIAN_NULL_SPACE_H_

// Numerical null space of a sparse Jacobian J (m x n) of any size, in CRS form
// (the column indices of a row in any order, as ceres::Problem::Evaluate
// gives them for a custom order of parameter blocks). All-zero
// columns (landmarks nothing observes) are null in closed form: they are
// taken out first and their unit vectors added to the basis. For the rest, the
// rank rule of numerical_rank.h: columns scaled to unit norm, J_s = J D, and a
// direction is null when its singular value is at most
// relative_tolerance * sigma_max(J_s) and a gap of at least min_gap separates
// it from the next; directions under the tolerance without such a gap are
// weak (returned apart, with their singular values).
//
// Dense (small n): the column-scaled SVD of numerical_rank.h.
// Sparse (large n): shifted inverse subspace iteration, never forming a dense
// n x n matrix. SuiteSparseQR factors [J_s; sqrt(beta) I] = Q R once
// (beta = shift * sigma_max^2, sigma_max by power iteration), so that
// R^T R = J_s^T J_s + beta I; each iteration solves
// X <- (J_s^T J_s + beta I)^{-1} X for a block of b vectors by two triangular
// solves with R and re-orthonormalises. A direction with singular value s is
// amplified by 1 / (s^2 + beta) relative to the others, so the block converges
// to the b smallest right singular vectors at the rate beta / (s_b^2 + beta)
// per iteration. A QR factor, not a Cholesky factor of J_s^T J_s: its backward
// error is eps |J_s|, so the null space is accurate to about
// eps sigma_max / s_{r} (s_r the smallest nonzero singular value), as with the
// dense SVD, where the normal equations would give eps (sigma_max / s_r)^2 —
// too coarse for long flights, whose weakest observable direction sits at
// ~1e-8 sigma_max. A Rayleigh-Ritz step on J_s itself (the SVD of the m x b
// matrix J_s X) gives the Ritz values; those at or below the tolerance are the
// null space. The iteration stops when the null-space estimate turns by less
// than convergence_rad between iterations, or stops improving below
// stagnation_rad (the rounding floor); the block doubles while it holds fewer
// than `guard` directions above the tolerance (to the whole space: then the
// dense SVD is used instead). Every null vector is verified:
// residual ||J_s n|| / sigma_max is reported. The basis is returned in the
// unscaled coordinates, orth(D N_s).

#include <cstdint>
#include <string>

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

#include "obslam/core/status.h"

namespace obslam {

enum class NullSpaceMethod { kAuto, kDense, kSparse };
std::string ToString(NullSpaceMethod method);

struct NullSpaceOptions {
  NullSpaceMethod method = NullSpaceMethod::kAuto;
  double relative_tolerance = 1e-9;
  double min_gap = 1e3;
  // kAuto is dense when J has at most this many columns and entries.
  int dense_max_columns = 400;
  double dense_max_entries = 2e7;
  // Sparse path.
  double shift = 1e-18;        // beta / sigma_max^2
  int initial_block = 12;
  int guard = 4;               // non-null Ritz vectors kept in the block
  int max_iterations = 200;
  double convergence_rad = 1e-12;
  // Below this change per iteration, three iterations that no longer halve
  // it mean the rounding floor of the solves is reached: stop there.
  double stagnation_rad = 1e-8;
  std::uint64_t seed = 1;
};

struct JacobianNullSpace {
  NullSpaceMethod method = NullSpaceMethod::kDense;  // kDense or kSparse
  int rows = 0;
  int columns = 0;
  int nullity() const { return static_cast<int>(basis.cols()); }
  Eigen::MatrixXd basis;  // columns x nullity, orthonormal, unscaled coordinates
  // Weak directions: columns x weak, unit columns (unscaled coordinates),
  // and their singular values (of J_s, for the scaled direction).
  Eigen::MatrixXd weak;
  Eigen::VectorXd weak_singular_values;
  double sigma_max = 0.0;  // of J_s
  double tolerance = 0.0;  // absolute, on the singular values of J_s
  // The smallest singular values of J_s computed, ascending (dense: all).
  Eigen::VectorXd smallest_singular_values;
  // The smallest singular value above the null ones over the largest null
  // one (+inf when that is exactly zero, or none is null).
  double gap = 0.0;
  double max_residual = 0.0;  // max over null vectors of ||J_s n_s|| / sigma_max
  int deflated = 0;           // all-zero columns, null in closed form
  int iterations = 0;         // sparse path
  double last_change_rad = 0.0;  // sparse path: turn of the null space in the last iteration
  int block = 0;              // sparse path: final block size
  double seconds = 0.0;
};

StatusOr<JacobianNullSpace> ComputeJacobianNullSpace(const ceres::CRSMatrix& J,
                                                     const NullSpaceOptions& options = {});

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_JACOBIAN_NULL_SPACE_H_
