#ifndef OBSLAM_DIAGNOSTICS_NUMERICAL_RANK_H_
#define OBSLAM_DIAGNOSTICS_NUMERICAL_RANK_H_

// Numerical rank and null space of a matrix whose columns carry different
// units (m, m/s, rad).
//
// Columns are scaled to unit Euclidean norm, Q_s = Q D with D = diag(1/|q_j|)
// (all-zero columns keep scale 1), and the SVD of Q_s itself is taken (never of
// Q^T Q, which would square its condition number). The rank is the number of
// singular values above tolerance = relative_tolerance * sigma_1, so the
// answer does not change when a column's unit changes (m to km) — except that
// a direction is called null only across a gap: the null directions are the
// smallest k singular values at or below the tolerance such that
// sigma_{n-k} / sigma_{n-k+1} >= min_gap (the largest such k; all of them when
// every singular value is at or below the tolerance). Directions at or below
// the tolerance but above that gap are weak: counted in the rank, reported
// with their singular values. The gap sigma_r / sigma_{r+1} at the decision
// says how clear it was. The null space is
// returned as an orthonormal basis in the original (unscaled) coordinates:
// N = orth(D V_null), accurate to about eps * max(D) / min(D) (the ratio of the
// largest to the smallest column scale).

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace obslam {

struct RankOptions {
  double relative_tolerance = 1e-9;
  double min_gap = 1e3;
};

// The split of ascending singular values s_0 <= s_1 <= ... at or below
// `tolerance` into null (the first `null`) and weak (the next `weak`), by
// the gap rule above; values beyond the vector are taken to be larger than
// the tolerance (a partial spectrum, as subspace iteration gives). gap:
// s_null / s_{null-1} (+inf when s_{null-1} = 0, when no value follows, or
// when nothing is null).
struct NullSplit {
  int null = 0;
  int weak = 0;
  double gap = std::numeric_limits<double>::infinity();
};
NullSplit SplitAtGap(const Eigen::VectorXd& ascending, double tolerance, double min_gap);

// Of the `nullity` null singular values at the start of an ascending
// spectrum s (relative to sigma_1), whether the largest `extra` stand apart
// from the others and from rounding: s_k >= min_gap * max(s_{k-1}, eps) at
// k = nullity - extra, eps the machine epsilon. Those `extra` are then
// resolved, however small: weakly observable directions that the rank
// tolerance counts as null, above the exact ones. Needs 1 <= k and
// nullity <= s.size(); gap: s_k / max(s_{k-1}, eps).
struct ToleranceSplit {
  bool found = false;
  double gap = 0.0;
  Eigen::VectorXd values;  // s_k ... s_{nullity-1}
};
ToleranceSplit SplitNullAbove(const Eigen::VectorXd& ascending, int nullity, int extra, double min_gap);

struct RankResult {
  int columns = 0;
  int rank = 0;  // weak directions included
  int weak = 0;  // at or below the tolerance without a gap
  int nullity() const { return columns - rank; }
  Eigen::VectorXd singular_values;  // of the scaled matrix, descending.
  double tolerance = 0.0;           // absolute threshold on singular_values.
  // sigma_rank / sigma_{rank+1}; +inf when the matrix has full column rank
  // or sigma_{rank+1} is exactly zero, 0 when the matrix is zero.
  double gap = std::numeric_limits<double>::infinity();
  // The null space: the unit axes e_j of `null_axes` (ascending), columns j
  // that are identically zero in the matrix, null in closed form (the
  // landmarks nothing observes; only landmark_eliminated_tom.h gives any),
  // and `null_space`, columns x (nullity - null_axes), an orthonormal basis of
  // the rest in unscaled coordinates, zero in the axes' rows. Held apart so
  // that thousands of unseen landmarks do not make a dense basis of them.
  std::vector<int> null_axes;
  Eigen::MatrixXd null_space;
  // columns x nullity: null_space, then the axes.
  Eigen::MatrixXd NullBasis() const;
  // columns x weak, unit columns in unscaled coordinates, column i for
  // singular_values[rank - weak + i].
  Eigen::MatrixXd weak_space;
};

RankResult ComputeNumericalRank(const Eigen::MatrixXd& Q, const RankOptions& options = {});

// Largest principal angle between the null spaces of a and b (subspace.h's
// MaxPrincipalAngle of their whole bases); the axes both share are not formed.
double MaxNullSpaceAngle(const RankResult& a, const RankResult& b);

// Rank decision from the singular values of an already column-scaled matrix,
// shared by every path that computes them (dense SVD, landmark elimination).
struct RankDecision {
  int rank = 0;  // weak directions included
  int weak = 0;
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
