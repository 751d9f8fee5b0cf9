#ifndef OBSLAM_SOLVER_SRC_NORMAL_MATRIX_H_
#define OBSLAM_SOLVER_SRC_NORMAL_MATRIX_H_

// The normal matrix A = (J D)^T (J D) of a column-scaled sparse Jacobian
// (D diagonal), formed in dense blocks, for the sparse Cholesky factor
// (sparse_normal_cholesky.h), and of some of its rows for the noise fit's
// traces (noise_consistency.h).
//
// The columns are cut at every end of a run of consecutive columns in some
// row: a least-squares Jacobian, whose residual blocks Ceres writes with
// every column of their parameter blocks, is cut at its parameter blocks.
// Consecutive rows with the same columns (the rows of one residual block,
// and of residual blocks on the same parameter blocks, such as a landmark's
// pixels seen from the frames after one keyframe) are one dense matrix M,
// whose M^T M is added into the blocks of A their columns meet. The work is
// that of dense products plus an index lookup per pair of blocks, where a
// product entry by entry (CHOLMOD's A A^T of J^T) pays an index operation per
// multiply: on the 240 s stereo corridor its analysis and factorization took
// 1.2 s, most of it forming A twice.

#include <utility>
#include <vector>

#include <ceres/crs_matrix.h>
#include <Eigen/Core>

namespace obslam::internal {

// The upper triangle of a symmetric n x n matrix in compressed columns, row
// indices ascending in each column (CHOLMOD's stype = 1 layout).
struct UpperTriangleCsc {
  int n = 0;
  std::vector<int> p;     // n + 1 column starts
  std::vector<int> i;     // row indices
  std::vector<double> x;  // values
};

// column_scale: the diagonal of D, one entry per column of J. J's rows hold
// their columns in ascending order (Ceres' CRSMatrix does).
UpperTriangleCsc NormalMatrix(const ceres::CRSMatrix& J, const Eigen::VectorXd& column_scale);
// The same of the rows `rows` of J alone: ranges [begin, end), disjoint.
using RowRanges = std::vector<std::pair<int, int>>;
UpperTriangleCsc NormalMatrix(const ceres::CRSMatrix& J, const Eigen::VectorXd& column_scale, const RowRanges& rows);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_NORMAL_MATRIX_H_
