#include "obslam/diagnostics/observable_modes.h"

#include <cmath>

#include <Eigen/SVD>

#include "obslam/diagnostics/numerical_rank.h"

namespace obslam {

namespace {

constexpr double kObservableTolerance = 1e-7;  // |C N| / |C|, N orthonormal.
constexpr double kIndependenceTolerance = 1e-6;
constexpr int kMaxLandmarksForComponents = 40;
constexpr const char* kAxis[3] = {"x", "y", "z"};

// A named functional: rows of C (k x n), as named (not normalised).
struct Functional {
  std::string name;
  Eigen::MatrixXd C;
};

class ModeNamer {
 public:
  ModeNamer(int columns, const Eigen::MatrixXd& null_space, int rank)
      : N_(null_space), rank_(rank), S_(columns, 0) {}

  int dimension() const { return static_cast<int>(S_.cols()) + bulk_dimension_; }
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

  bool Observable(const Eigen::MatrixXd& C) const {
    if (N_.cols() == 0) return true;
    const Eigen::MatrixXd Cn = C.rowwise().normalized();
    return (Cn * N_).norm() <= kObservableTolerance * Cn.norm();
  }

  // Keeps f if observable and independent of what is kept; returns whether kept.
  bool Offer(const Functional& f) {
    if (done() || !Observable(f.C)) return false;
    Eigen::MatrixXd R = f.C.rowwise().normalized().transpose();
    if (S_.cols() > 0) R -= S_ * (S_.transpose() * R);
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(R, Eigen::ComputeThinU);
    const Eigen::VectorXd s = svd.singularValues();
    if (s.size() < f.C.rows() || s[s.size() - 1] < kIndependenceTolerance) return false;
    Eigen::MatrixXd grown(S_.rows(), S_.cols() + R.cols());
    grown << S_, svd.matrixU();
    S_ = grown;
    modes_.named.push_back(f.name);
    modes_.named_dimension = dimension();
    return true;
  }

 private:
  const Eigen::MatrixXd& N_;
  int rank_;
  Eigen::MatrixXd S_;  // orthonormal basis of the kept functionals' span.
  int bulk_dimension_ = 0;
  ObservableModes modes_;
};

// Rows selecting a 3-block at `offset`, minus the 3-block at `minus` (or -1).
Eigen::MatrixXd BlockRows(int columns, int offset, int minus) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3, columns);
  C.block(0, offset, 3, 3).setIdentity();
  if (minus >= 0) C.block(0, minus, 3, 3) -= Eigen::Matrix3d::Identity();
  return C;
}

}  // namespace

ObservableModes NameObservableModes(const StateLayout& layout, const Eigen::MatrixXd& null_space,
                                    int rank) {
  const int n = layout.columns();
  ModeNamer namer(n, null_space, rank);

  const bool large = layout.num_landmarks() > kMaxLandmarksForComponents;
  // Blocks, in the candidate order of the header comment.
  std::vector<Functional> blocks;
  const int vehicle_blocks = layout.vehicle_dim() / 3;
  for (int b = 0; b < vehicle_blocks; ++b) {
    blocks.push_back({layout.VehicleBlockName(0, b), BlockRows(n, 3 * b, -1)});
  }
  if (!large) {
    for (int l = 0; l < layout.num_landmarks(); ++l) {
      blocks.push_back({layout.LandmarkName(l), BlockRows(n, layout.LandmarkOffset(l), -1)});
    }
  }
  // Reference landmark: the last one not entirely free.
  int ref = -1;
  for (int l = layout.num_landmarks() - 1; l >= 0 && ref < 0; --l) {
    const Eigen::MatrixXd axes = BlockRows(n, layout.LandmarkOffset(l), -1);
    const double in_null = null_space.cols() == 0 ? 0.0 : (axes * null_space).norm();
    if (in_null < std::sqrt(3.0) * (1.0 - 1e-9)) ref = l;
  }
  if (ref >= 0) {
    const std::string ref_name = layout.LandmarkName(ref);
    blocks.push_back({"dp - " + ref_name, BlockRows(n, 0, layout.LandmarkOffset(ref))});
    for (int l = 0; l < layout.num_landmarks() && !large; ++l) {
      if (l == ref) continue;
      blocks.push_back({layout.LandmarkName(l) + " - " + ref_name,
                        BlockRows(n, layout.LandmarkOffset(l), layout.LandmarkOffset(ref))});
    }
    for (int l = 0; l < layout.num_landmarks() && !large; ++l) {
      if (l == ref) continue;
      blocks.push_back({"dp - " + layout.LandmarkName(l), BlockRows(n, 0, layout.LandmarkOffset(l))});
    }
  }
  for (const Functional& f : blocks) namer.Offer(f);

  // Components of every block.
  std::vector<Functional> components;
  for (const Functional& f : blocks) {
    const bool compound = f.name.find(' ') != std::string::npos;
    for (int a = 0; a < 3; ++a) {
      const std::string name = compound ? "(" + f.name + ")_" + kAxis[a] : f.name + "_" + kAxis[a];
      components.push_back({name, f.C.row(a)});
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
      vehicle.push_back({layout.VehicleBlockName(0, b) + "_" + kAxis[a], blocks[b].C.row(a)});
    }
  }
  for (const Functional& c : components) {
    if (namer.done()) break;
    if (namer.Observable(c.C)) continue;
    const Eigen::RowVectorXd cn = c.C * null_space;
    for (const Functional& e : vehicle) {
      const Eigen::RowVectorXd en = e.C * null_space;
      const double ee = en.squaredNorm();
      if (e.name == c.name || !(ee > 1e-24)) continue;
      const double alpha = -cn.dot(en) / ee;
      if (!(std::abs(alpha) < 1e6)) continue;
      const Eigen::MatrixXd C = c.C + alpha * e.C;
      if (namer.Offer({FormatCombination({c.name, e.name}, {1.0, alpha}), C})) break;
    }
  }

  // Large maps: the landmark differences dm_l - dm_ref as one family. Each
  // involves its own dm_l, so the observable ones are independent of each
  // other and of the vehicle functionals above.
  if (large && ref >= 0 && !namer.done()) {
    int observable = 0;
    for (int l = 0; l < layout.num_landmarks(); ++l) {
      if (l != ref && namer.Observable(BlockRows(n, layout.LandmarkOffset(l), layout.LandmarkOffset(ref)))) {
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
