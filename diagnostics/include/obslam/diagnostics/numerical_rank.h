#ifndef OBSLAM_DIAGNOSTICS_NUMERICAL_RANK_H_
#define OBSLAM_DIAGNOSTICS_NUMERICAL_RANK_H_

// Numerical rank and null space of a matrix whose columns carry different
// units (m, m/s, rad).
//
// Columns are scaled to unit Euclidean norm, Q_s = Q D with D = diag(1/|q_j|)
// (all-zero columns keep scale 1), and the SVD of Q_s itself is taken (never of
// Q^T Q, which would square its condition number). The rank is the number of
// singular values above tolerance = relative_tolerance * sigma_1, so the
// answer does not change when a column's unit changes (m to km). The gap
// sigma_r / sigma_{r+1} says how clear the decision was. The null space is
// returned as an orthonormal basis in the original (unscaled) coordinates:
// N = orth(D V_null), accurate to about eps * max(D) / min(D) (the ratio of the
// largest to the smallest column scale).

#include <limits>

#include <Eigen/Core>

namespace obslam {

struct RankOptions {
  double relative_tolerance = 1e-9;
};

struct RankResult {
  int columns = 0;
  int rank = 0;
  int nullity() const { return columns - rank; }
  Eigen::VectorXd singular_values;  // of the scaled matrix, descending.
  double tolerance = 0.0;           // absolute threshold on singular_values.
  // sigma_rank / sigma_{rank+1}; +inf when the matrix has full column rank
  // or sigma_{rank+1} is exactly zero, 0 when the matrix is zero.
  double gap = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd null_space;  // columns x nullity, orthonormal, unscaled coordinates.
};

RankResult ComputeNumericalRank(const Eigen::MatrixXd& Q, const RankOptions& options = {});

// Rank decision from the singular values of an already column-scaled matrix,
// shared by every path that computes them (dense SVD, landmark elimination).
struct RankDecision {
  int rank = 0;
  double tolerance = 0.0;
  double gap = std::numeric_limits<double>::infinity();
};
RankDecision DecideRank(const Eigen::VectorXd& singular_values_descending,
                        const RankOptions& options);

// Unit-norm column scales D (1 for zero columns) of Q.
Eigen::VectorXd UnitColumnScales(const Eigen::MatrixXd& Q);

// Orthonormal basis of the column span of A (A assumed of full column rank).
Eigen::MatrixXd OrthonormalBasis(const Eigen::MatrixXd& A);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_NUMERICAL_RANK_H_
