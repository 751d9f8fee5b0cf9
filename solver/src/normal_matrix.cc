#include "normal_matrix.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include <glog/logging.h>

namespace obslam::internal {

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The column blocks: the columns cut at every start and end of a run of
// consecutive columns in a row of J.
struct ColumnBlocks {
  std::vector<int> start;     // block -> first column; start.back() == n
  std::vector<int> block_of;  // column -> block
  int size(int b) const { return start[static_cast<std::size_t>(b) + 1] - start[static_cast<std::size_t>(b)]; }
  int count() const { return static_cast<int>(start.size()) - 1; }
};

ColumnBlocks CutColumns(const ceres::CRSMatrix& J) {
  std::vector<char> cut(static_cast<std::size_t>(J.num_cols) + 1, 0);
  cut.front() = cut.back() = 1;
  for (int r = 0; r < J.num_rows; ++r) {
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) {
      const int c = J.cols[k];
      DCHECK(k == J.rows[r] || J.cols[k - 1] < c) << "row " << r << " of J: columns not ascending";
      if (k == J.rows[r] || J.cols[k - 1] + 1 != c) {
        cut[static_cast<std::size_t>(c)] = 1;
        if (k > J.rows[r]) cut[static_cast<std::size_t>(J.cols[k - 1]) + 1] = 1;
      }
    }
    if (J.rows[r + 1] > J.rows[r]) cut[static_cast<std::size_t>(J.cols[J.rows[r + 1] - 1]) + 1] = 1;
  }
  ColumnBlocks b;
  b.block_of.resize(static_cast<std::size_t>(J.num_cols));
  for (int c = 0; c < J.num_cols; ++c) {
    if (cut[static_cast<std::size_t>(c)]) b.start.push_back(c);
    b.block_of[static_cast<std::size_t>(c)] = static_cast<int>(b.start.size()) - 1;
  }
  b.start.push_back(J.num_cols);
  return b;
}

// Whether rows a and b of J hold the same columns.
bool SameColumns(const ceres::CRSMatrix& J, int a, int b) {
  const int n = J.rows[a + 1] - J.rows[a];
  return n == J.rows[b + 1] - J.rows[b] &&
         std::memcmp(&J.cols[J.rows[a]], &J.cols[J.rows[b]], static_cast<std::size_t>(n) * sizeof(int)) == 0;
}

// The blocks of A that some row group meets, each stored dense in column
// major order: A_IJ for block rows I <= J.
class BlockUpperTriangle {
 public:
  explicit BlockUpperTriangle(const ColumnBlocks& blocks) : blocks_(blocks), above_(blocks.count()) {}

  // Adds M^T M for the rows M of a group, whose sorted columns are `cols`.
  void AddGram(const double* M_values, int rows, const int* cols, int k) {
    const Eigen::Map<const RowMajorMatrix> M(M_values, rows, k);
    gram_.setZero(k, k);
    gram_.selfadjointView<Eigen::Upper>().rankUpdate(M.transpose());
    // The group's columns, block by block: (block, offset in cols).
    segments_.clear();
    for (int o = 0; o < k; o += blocks_.size(segments_.back().first)) {
      segments_.emplace_back(blocks_.block_of[static_cast<std::size_t>(cols[o])], o);
    }
    for (std::size_t a = 0; a < segments_.size(); ++a) {
      const auto [I, oi] = segments_[a];
      for (std::size_t b = a; b < segments_.size(); ++b) {
        const auto [Jb, oj] = segments_[b];
        Eigen::Map<Eigen::MatrixXd> A_IJ(Slot(I, Jb), blocks_.size(I), blocks_.size(Jb));
        A_IJ += gram_.block(oi, oj, blocks_.size(I), blocks_.size(Jb));
      }
    }
  }

  // The upper triangle in compressed columns, scaled D A D.
  UpperTriangleCsc Compress(const Eigen::VectorXd& d) {
    UpperTriangleCsc A;
    A.n = blocks_.start.back();
    A.p.assign(static_cast<std::size_t>(A.n) + 1, 0);
    for (int Jb = 0; Jb < blocks_.count(); ++Jb) {
      std::vector<int>& above = above_[static_cast<std::size_t>(Jb)];
      std::sort(above.begin(), above.end());
      int rows_above = 0;
      for (int I : above) rows_above += I < Jb ? blocks_.size(I) : 0;
      const bool diagonal = !above.empty() && above.back() == Jb;
      for (int j = 0; j < blocks_.size(Jb); ++j) {
        const int c = blocks_.start[static_cast<std::size_t>(Jb)] + j;
        A.p[static_cast<std::size_t>(c) + 1] = A.p[static_cast<std::size_t>(c)] + rows_above + (diagonal ? j + 1 : 0);
      }
    }
    A.i.resize(static_cast<std::size_t>(A.p.back()));
    A.x.resize(A.i.size());
    for (int Jb = 0; Jb < blocks_.count(); ++Jb) {
      for (int j = 0; j < blocks_.size(Jb); ++j) {
        const int c = blocks_.start[static_cast<std::size_t>(Jb)] + j;
        auto at = static_cast<std::size_t>(A.p[static_cast<std::size_t>(c)]);
        for (int I : above_[static_cast<std::size_t>(Jb)]) {
          const double* A_IJ = slots_.data() + slot_of_.at(Key(I, Jb));
          const int rows = I < Jb ? blocks_.size(I) : j + 1;
          for (int i = 0; i < rows; ++i, ++at) {
            const int r = blocks_.start[static_cast<std::size_t>(I)] + i;
            A.i[at] = r;
            A.x[at] = d[r] * A_IJ[static_cast<std::size_t>(j) * blocks_.size(I) + i] * d[c];
          }
        }
      }
    }
    return A;
  }

 private:
  static std::uint64_t Key(int I, int J) { return (static_cast<std::uint64_t>(I) << 32) | static_cast<std::uint32_t>(J); }

  double* Slot(int I, int J) {
    const auto [it, added] = slot_of_.try_emplace(Key(I, J), slots_.size());
    if (added) {
      slots_.resize(slots_.size() + static_cast<std::size_t>(blocks_.size(I)) * blocks_.size(J), 0.0);
      above_[static_cast<std::size_t>(J)].push_back(I);
    }
    return slots_.data() + it->second;
  }

  const ColumnBlocks& blocks_;
  std::unordered_map<std::uint64_t, std::size_t> slot_of_;  // (I, J) -> offset in slots_
  std::vector<double> slots_;
  std::vector<std::vector<int>> above_;  // block column J -> its block rows I <= J
  Eigen::MatrixXd gram_;
  std::vector<std::pair<int, int>> segments_;
};

}  // namespace

UpperTriangleCsc NormalMatrix(const ceres::CRSMatrix& J, const Eigen::VectorXd& column_scale) {
  return NormalMatrix(J, column_scale, {{0, J.num_rows}});
}

UpperTriangleCsc NormalMatrix(const ceres::CRSMatrix& J, const Eigen::VectorXd& column_scale, const RowRanges& rows) {
  const ColumnBlocks blocks = CutColumns(J);
  BlockUpperTriangle A(blocks);
  for (const auto& [begin, end] : rows) {
    for (int r = begin; r < end;) {
      int next = r + 1;
      while (next < end && SameColumns(J, r, next)) ++next;
      const int k = J.rows[r + 1] - J.rows[r];
      if (k > 0) A.AddGram(&J.values[J.rows[r]], next - r, &J.cols[J.rows[r]], k);
      r = next;
    }
  }
  return A.Compress(column_scale);
}

}  // namespace obslam::internal
