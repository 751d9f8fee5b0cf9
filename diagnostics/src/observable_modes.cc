#include "obslam/diagnostics/observable_modes.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "obslam/diagnostics/numerical_rank.h"

namespace obslam {

namespace {

constexpr double kObservableTolerance = 1e-7;  // |C N| / |C|, N orthonormal.
constexpr double kIndependenceTolerance = 1e-6;
constexpr int kMaxLandmarksForComponents = 40;
constexpr int kInitialBasisColumns = 64;  // the kept basis grows by doubling from here
constexpr const char* kAxis[3] = {"x", "y", "z"};

// A named functional: the k x n rows C (as named, not normalised), zero
// outside `columns`; C_cols holds the columns `columns` of C. Candidates touch
// at most kMaxColumns columns, so they live on the stack, and products with N
// and with the kept basis gather rows.
constexpr int kMaxColumns = 8;
struct Functional {
  std::string name;
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxColumns, 1> columns;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, 3, kMaxColumns> C_cols;

  template <typename Derived>
  Eigen::MatrixXd Times(const Eigen::MatrixBase<Derived>& M) const {  // C M, M with n rows
    return C_cols * M(columns, Eigen::all);
  }
  Functional Normalized() const { return {std::string(), columns, C_cols.rowwise().normalized()}; }
};

class ModeNamer {
 public:
  ModeNamer(int columns, const Eigen::MatrixXd& null_space, const std::vector<int>& null_axes, int rank)
      : N_(null_space),
        is_axis_(static_cast<std::size_t>(columns), false),
        rank_(rank),
        S_(columns, std::min(std::max(rank, 0), kInitialBasisColumns)) {
    for (int j : null_axes) is_axis_[static_cast<std::size_t>(j)] = true;
  }

  // Whether f weights a null axis (then no completion makes it observable).
  bool TouchesAxis(const Functional& f) const {
    for (Eigen::Index i = 0; i < f.columns.size(); ++i) {
      if (is_axis_[static_cast<std::size_t>(f.columns[i])] && f.C_cols.col(i).norm() > 0.0) return true;
    }
    return false;
  }

  int dimension() const { return kept_ + bulk_dimension_; }
  bool done() const { return dimension() >= rank_; }

  // Keeps a family of functionals known to be independent of each other and
  // of everything offered before (each involves columns no other one does),
  // without adding them to the basis: for landmark differences on large maps.
  void AddIndependent(const std::string& name, int dimension) {
    modes_.named.push_back(name);
    bulk_dimension_ += dimension;
    modes_.named_dimension = this->dimension();
  }
  const ObservableModes& modes() const { return modes_; }

  bool Observable(const Functional& f) const { return NormalizedObservable(f.Normalized()); }

  bool Offer(const Functional& f) {
    return Offer(f, [&f] { return f.name; });
  }

  // Keeps f if observable and independent of what is kept; returns whether kept.
  // Independence: the smallest singular value of the normalised rows' part
  // off the kept span, R = C_n^T - S S^T C_n^T, at least
  // kIndependenceTolerance. Its Gram matrix C_n C_n^T - T^T T (T = S^T C_n^T)
  // costs only the gathered rows of S, and rejects what is clearly dependent;
  // R itself decides the rest. `name()` names what is kept.
  template <typename Name>
  bool Offer(const Functional& f, const Name& name) {
    if (done()) return false;
    const Functional n = f.Normalized();
    if (!NormalizedObservable(n)) return false;
    const auto S = S_.leftCols(kept_);
    const Eigen::MatrixXd T = n.Times(S).transpose();  // kept x k
    const Eigen::MatrixXd G = n.C_cols * n.C_cols.transpose() - T.transpose() * T;
    const double clear = 0.25 * kIndependenceTolerance * kIndependenceTolerance;
    if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues()[0] < clear) {
      return false;
    }
    Eigen::MatrixXd R = -(S * T);
    R(n.columns, Eigen::all) += n.C_cols.transpose();
    // Projected twice ("twice is enough"): R, and so the kept basis, stays
    // orthogonal to S to rounding, which the Gram test above relies on.
    R -= S * (S.transpose() * R);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeThinU);
    const Eigen::VectorXd s = svd.singularValues();
    const int k = static_cast<int>(f.C_cols.rows());
    if (s.size() < k || s[s.size() - 1] < kIndependenceTolerance) return false;
    if (kept_ + k > S_.cols()) {
      S_.conservativeResize(Eigen::NoChange, std::max<Eigen::Index>(kept_ + k, 2 * S_.cols()));
    }
    S_.middleCols(kept_, k) = svd.matrixU();
    kept_ += k;
    modes_.named.push_back(name());
    modes_.named_dimension = dimension();
    return true;
  }

 private:
  // n: normalised rows.
  bool NormalizedObservable(const Functional& n) const {
    if (TouchesAxis(n)) return false;
    return N_.cols() == 0 || n.Times(N_).norm() <= kObservableTolerance * n.C_cols.norm();
  }

  const Eigen::MatrixXd& N_;
  std::vector<bool> is_axis_;  // per column: a null axis
  int rank_;
  Eigen::MatrixXd S_;  // its first kept_ columns: orthonormal basis of the kept functionals' span.
  int kept_ = 0;
  int bulk_dimension_ = 0;
  ObservableModes modes_;
};

// Rows selecting the 3-block at `offset`, minus the 3-block at `minus` (or -1).
Functional BlockRows(std::string name, int offset, int minus) {
  const int width = minus >= 0 ? 6 : 3;
  Functional f{std::move(name), decltype(Functional::columns)(width), decltype(Functional::C_cols)(3, width)};
  for (int a = 0; a < 3; ++a) f.columns[a] = offset + a;
  f.C_cols.leftCols<3>().setIdentity();
  if (minus >= 0) {
    for (int a = 0; a < 3; ++a) f.columns[3 + a] = minus + a;
    f.C_cols.rightCols<3>() = -Eigen::Matrix3d::Identity();
  }
  return f;
}

// Row a of f.
Functional Row(std::string name, const Functional& f, int a) {
  return {std::move(name), f.columns, f.C_cols.row(a)};
}

// c + alpha e, both single rows, e on one column (unnamed).
Functional Completed(const Functional& c, double alpha, const Functional& e) {
  Functional f{std::string(), c.columns, c.C_cols};
  for (Eigen::Index i = 0; i < e.columns.size(); ++i) {
    if (e.C_cols(0, i) == 0.0) continue;
    Eigen::Index at = 0;
    while (at < f.columns.size() && f.columns[at] != e.columns[i]) ++at;
    if (at == f.columns.size()) {
      f.columns.conservativeResize(at + 1);
      f.C_cols.conservativeResize(1, at + 1);
      f.columns[at] = e.columns[i];
      f.C_cols(0, at) = 0.0;
    }
    f.C_cols(0, at) += alpha * e.C_cols(0, i);
  }
  return f;
}

}  // namespace

ObservableModes NameObservableModes(const StateLayout& layout, const Eigen::MatrixXd& null_space,
                                    const std::vector<int>& null_axes, int rank) {
  const int n = layout.columns();
  ModeNamer namer(n, null_space, null_axes, rank);

  const bool large = layout.num_landmarks() > kMaxLandmarksForComponents;
  // Blocks, in the candidate order of the header comment.
  std::vector<Functional> blocks;
  const int vehicle_blocks = layout.vehicle_dim() / 3;
  for (int b = 0; b < vehicle_blocks; ++b) blocks.push_back(BlockRows(layout.VehicleBlockName(0, b), 3 * b, -1));
  if (!large) {
    for (int l = 0; l < layout.num_landmarks(); ++l) {
      blocks.push_back(BlockRows(layout.LandmarkName(l), layout.LandmarkOffset(l), -1));
    }
  }
  // Reference landmark: the last one not entirely free.
  int ref = -1;
  for (int l = layout.num_landmarks() - 1; l >= 0 && ref < 0; --l) {
    if (namer.TouchesAxis(BlockRows("", layout.LandmarkOffset(l), -1))) continue;  // unobserved
    const double in_null = null_space.middleRows(layout.LandmarkOffset(l), 3).norm();
    if (in_null < std::sqrt(3.0) * (1.0 - 1e-9)) ref = l;
  }
  if (ref >= 0) {
    const std::string ref_name = layout.LandmarkName(ref);
    blocks.push_back(BlockRows("dp - " + ref_name, 0, layout.LandmarkOffset(ref)));
    for (int l = 0; l < layout.num_landmarks() && !large; ++l) {
      if (l == ref) continue;
      blocks.push_back(
          BlockRows(layout.LandmarkName(l) + " - " + ref_name, layout.LandmarkOffset(l), layout.LandmarkOffset(ref)));
    }
    for (int l = 0; l < layout.num_landmarks() && !large; ++l) {
      if (l == ref) continue;
      blocks.push_back(BlockRows("dp - " + layout.LandmarkName(l), 0, layout.LandmarkOffset(l)));
    }
  }
  for (const Functional& f : blocks) namer.Offer(f);

  // Components of every block.
  std::vector<Functional> components;
  for (const Functional& f : blocks) {
    const bool compound = f.name.find(' ') != std::string::npos;
    for (int a = 0; a < 3; ++a) {
      const std::string name = compound ? "(" + f.name + ")_" + kAxis[a] : f.name + "_" + kAxis[a];
      components.push_back(Row(name, f, a));
    }
  }
  for (const Functional& f : components) namer.Offer(f);

  // Components completed by one vehicle component: c + alpha e, alpha from
  // (c + alpha e)^T N = 0 in least squares.
  std::vector<Functional> vehicle;  // psi first: yaw is the usual coupling; then the biases.
  std::vector<int> completion = {2, 1, 0};
  for (int b = 3; b < vehicle_blocks; ++b) completion.push_back(b);
  for (int b : completion) {
    for (int a = 0; a < 3; ++a) {
      vehicle.push_back(Row(layout.VehicleBlockName(0, b) + "_" + kAxis[a], blocks[b], a));
    }
  }
  std::vector<Eigen::RowVectorXd> vehicle_in_null;
  for (const Functional& e : vehicle) vehicle_in_null.push_back(e.Times(null_space));
  for (const Functional& c : components) {
    if (namer.done()) break;
    if (namer.Observable(c) || namer.TouchesAxis(c)) continue;
    const Eigen::RowVectorXd cn = c.Times(null_space);
    for (std::size_t i = 0; i < vehicle.size(); ++i) {
      const Functional& e = vehicle[i];
      const Eigen::RowVectorXd& en = vehicle_in_null[i];
      const double ee = en.squaredNorm();
      if (e.name == c.name || !(ee > 1e-24)) continue;
      const double alpha = -cn.dot(en) / ee;
      if (!(std::abs(alpha) < 1e6)) continue;
      if (namer.Offer(Completed(c, alpha, e), [&] { return FormatCombination({c.name, e.name}, {1.0, alpha}); })) {
        break;
      }
    }
  }

  // Large maps: the landmark differences dm_l - dm_ref as one family. Each
  // involves its own dm_l, so the observable ones are independent of each
  // other and of the vehicle functionals above.
  if (large && ref >= 0 && !namer.done()) {
    int observable = 0;
    for (int l = 0; l < layout.num_landmarks(); ++l) {
      if (l != ref && namer.Observable(BlockRows("", layout.LandmarkOffset(l), layout.LandmarkOffset(ref)))) {
        ++observable;
      }
    }
    if (observable > 0) {
      namer.AddIndependent("dm_l - " + layout.LandmarkName(ref) + " for " + std::to_string(observable) +
                               " landmarks",
                           3 * observable);
    }
  }
  ObservableModes modes = namer.modes();
  modes.unnamed_dimension = rank - modes.named_dimension;
  return modes;
}

}  // namespace obslam
