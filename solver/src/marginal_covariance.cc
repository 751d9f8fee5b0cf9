#include "obslam/solver/marginal_covariance.h"

#include <chrono>
#include <cstdio>
#include <numeric>

#include <Eigen/QR>

#include "obslam/solver/gauge_block.h"
#include "information_at_solution.h"

namespace obslam {

namespace {

using internal::InformationAtSolution;
using internal::Layout;
using internal::SelectedInverse;
using internal::SolveForm;

// Rows `index` (-1: zero) of a dense n x k matrix.
Eigen::MatrixXd Rows(const Eigen::MatrixXd& X, const std::vector<int>& index) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(index.size()), X.cols());
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] >= 0) out.row(static_cast<Eigen::Index>(i)) = X.row(index[i]);
  }
  return out;
}

// S restricted to cols x cols, held coordinates (-1) as zero rows and columns.
Eigen::MatrixXd Embedded(const SelectedInverse& S, const std::vector<int>& cols) {
  std::vector<int> free, at;  // the free columns, and their places in cols
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (cols[i] < 0) continue;
    free.push_back(cols[i]);
    at.push_back(static_cast<int>(i));
  }
  const Eigen::MatrixXd compact = S.Block(free);
  const auto n = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
  out(at, at) = compact;
  return out;
}

// The map from the solve form's coordinates x to the covariance gauge,
// linear in x for every item a (a state, landmark or bias block):
//   x_a,world = E_a x + A_a W^T x
// so that, with X = S W,
//   Cov(a, b) = S_ab + A_a X_b^T + X_a A_b^T + A_a (W^T X) A_b^T.
// Two steps compose it (solve_form.h):
//   gauge block   y_a = x_a + B_a P_g delta    (B_a = GaugeBlockJacobian at the
//                 solution, P_g = the gauge manifold's PlusJacobian, delta
//                 g's tangent columns): W_1 = E_delta, A_1,a = B_a P_g;
//   unfixed gauge z = y - N N^T y with N the orthonormal world directions
//                 B U (U = SolveForm::unfixed_gauge) over every state and
//                 estimated landmark: the minimum-norm covariance along
//                 them. N^T y = N_c^T x + M delta, M = sum_b N_b^T A_1,b,
//                 N_c = N on the solve columns, so W = [E_delta, N_c] and
//                 A_a = [A_1,a - N_a M, -N_a].
// A bias block's B_a is the tilt's accelerometer-bias shift (gauge_block.h;
// zero without the tilt), and its N_a = 0: the gauge group leaves biases be.
// The fixed gauge has neither (A = 0): S is the covariance.
class GaugeMap {
 public:
  GaugeMap(SmootherProblem* p, const SolveForm& form, const Layout& c, const SelectedInverse& S) {
    const int K = p->num_keyframes();
    const int L = p->num_landmarks();
    const int n = form.gauge_spec.size;
    std::vector<Eigen::MatrixXd> B_state, B_landmark;
    for (int k = 0; k < K; ++k) B_state.emplace_back(GaugeBlockJacobian(p->State(k), form.gauge, form.gauge_spec));
    for (int l = 0; l < L; ++l) {
      B_landmark.emplace_back(p->landmark_known(l) ? GaugeJacobian<3>::Zero(3, n)
                                                  : GaugeBlockJacobian(p->Landmark(l), form.gauge, form.gauge_spec));
    }
    const int r = static_cast<int>(c.gauge.size());
    Eigen::MatrixXd P_g = Eigen::MatrixXd::Identity(n, r);
    if (form.gauge_manifold) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> V(n, r);
      form.gauge_manifold->PlusJacobian(form.gauge, V.data());
      P_g = V;
    }
    const int r0 = p->gauge() == GaugeMode::kFixed ? 0 : static_cast<int>(form.unfixed_gauge.cols());
    q_ = r + r0;
    state_A_.assign(static_cast<std::size_t>(K), Eigen::MatrixXd::Zero(9, q_));
    landmark_A_.assign(static_cast<std::size_t>(L), Eigen::MatrixXd::Zero(3, q_));
    bias_A_ = Eigen::MatrixXd::Zero(6, q_);
    if (q_ == 0) return;
    if (n == kTiltedGaugeBlockSize) bias_A_.topLeftCorner(3, r) = form.bias_shift.Jacobian(form.gauge) * P_g;
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(c.columns, q_);
    for (int i = 0; i < r; ++i) W(c.gauge[static_cast<std::size_t>(i)], i) = 1.0;
    for (int k = 0; k < K; ++k) state_A_[static_cast<std::size_t>(k)].leftCols(r) = B_state[static_cast<std::size_t>(k)] * P_g;
    for (int l = 0; l < L; ++l) {
      landmark_A_[static_cast<std::size_t>(l)].leftCols(r) = B_landmark[static_cast<std::size_t>(l)] * P_g;
    }
    if (r0 > 0) {
      // N over (states, estimated landmarks) in full coordinates, stacked.
      const int rows = 9 * K + 3 * L;
      Eigen::MatrixXd G(rows, n);
      for (int k = 0; k < K; ++k) G.middleRows(9 * k, 9) = B_state[static_cast<std::size_t>(k)];
      for (int l = 0; l < L; ++l) G.middleRows(9 * K + 3 * l, 3) = B_landmark[static_cast<std::size_t>(l)];
      const Eigen::MatrixXd N =
          Eigen::HouseholderQR<Eigen::MatrixXd>(G * form.unfixed_gauge).householderQ() * Eigen::MatrixXd::Identity(rows, r0);
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(r0, r);
      const auto rows_of = [&](bool state, int i) { return N.middleRows(state ? 9 * i : 9 * K + 3 * i, state ? 9 : 3); };
      for (int k = 0; k < K; ++k) M += rows_of(true, k).transpose() * state_A_[static_cast<std::size_t>(k)].leftCols(r);
      for (int l = 0; l < L; ++l) M += rows_of(false, l).transpose() * landmark_A_[static_cast<std::size_t>(l)].leftCols(r);
      const auto finish = [&](const Eigen::MatrixXd& N_a, const std::vector<int>& cols, Eigen::MatrixXd* A) {
        A->leftCols(r) -= N_a * M;
        A->rightCols(r0) = -N_a;
        for (std::size_t i = 0; i < cols.size(); ++i) {
          if (cols[i] >= 0) W.block(cols[i], r, 1, r0) = N_a.row(static_cast<Eigen::Index>(i));
        }
      };
      for (int k = 0; k < K; ++k) finish(rows_of(true, k), c.state[static_cast<std::size_t>(k)], &state_A_[static_cast<std::size_t>(k)]);
      for (int l = 0; l < L; ++l) {
        finish(rows_of(false, l), c.landmark[static_cast<std::size_t>(l)], &landmark_A_[static_cast<std::size_t>(l)]);
      }
    }
    X_ = S.Solve(W);
    WtX_ = W.transpose() * X_;
  }

  const Eigen::MatrixXd& StateA(int k) const { return state_A_[static_cast<std::size_t>(k)]; }
  const Eigen::MatrixXd& LandmarkA(int l) const { return landmark_A_[static_cast<std::size_t>(l)]; }
  // The same for every bias block: the tilt's accelerometer-bias shift.
  const Eigen::MatrixXd& BiasA() const { return bias_A_; }
  // Cov(a, b) in the covariance gauge from S_ab (solve form), for items with
  // solve columns cols_a, cols_b and world maps A_a, A_b.
  Eigen::MatrixXd Map(const Eigen::MatrixXd& S_ab, const std::vector<int>& cols_a, const Eigen::MatrixXd& A_a,
                      const std::vector<int>& cols_b, const Eigen::MatrixXd& A_b) const {
    if (q_ == 0) return S_ab;
    const Eigen::MatrixXd X_a = Rows(X_, cols_a), X_b = Rows(X_, cols_b);
    return S_ab + A_a * X_b.transpose() + X_a * A_b.transpose() + A_a * WtX_ * A_b.transpose();
  }

 private:
  int q_ = 0;
  std::vector<Eigen::MatrixXd> state_A_, landmark_A_;
  Eigen::MatrixXd bias_A_;
  Eigen::MatrixXd X_, WtX_;
};

// Cross-covariances of the requested landmarks with every state and with
// each other: S E_l by one solve per landmark, then mapped.
Status FillCrossCovariances(const SmootherProblem& p, const Layout& c, const SelectedInverse& S, const GaugeMap& map,
                            const std::vector<int>& requested, MarginalCovariances* out) {
  const std::size_t n = requested.size();
  out->state_landmark.assign(n, {});
  out->landmark_landmark = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(n), 3 * static_cast<Eigen::Index>(n));
  for (int l : requested) {
    if (l < 0 || l >= p.num_landmarks()) return Status::Error("covariance: no landmark slot " + std::to_string(l));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int l = requested[i];
    const std::vector<int>& cols_l = c.landmark[static_cast<std::size_t>(l)];
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(c.columns, 3);
    for (int j = 0; j < 3; ++j) {
      if (cols_l[static_cast<std::size_t>(j)] >= 0) E(cols_l[static_cast<std::size_t>(j)], j) = 1.0;
    }
    Eigen::MatrixXd Y = S.Solve(E);  // S E_l; zero columns where l is held
    for (int j = 0; j < 3; ++j) {
      if (cols_l[static_cast<std::size_t>(j)] < 0) Y.col(j).setZero();
    }
    for (int k = 0; k < p.num_keyframes(); ++k) {
      const std::vector<int>& cols_k = c.state[static_cast<std::size_t>(k)];
      out->state_landmark[i].push_back(map.Map(Rows(Y, cols_k), cols_k, map.StateA(k), cols_l, map.LandmarkA(l)));
    }
    for (std::size_t i2 = 0; i2 < n; ++i2) {
      const int l2 = requested[i2];
      const std::vector<int>& cols_l2 = c.landmark[static_cast<std::size_t>(l2)];
      out->landmark_landmark.block<3, 3>(3 * static_cast<Eigen::Index>(i2), 3 * static_cast<Eigen::Index>(i)) =
          map.Map(Rows(Y, cols_l2), cols_l2, map.LandmarkA(l2), cols_l, map.LandmarkA(l));
    }
  }
  return Status::Ok();
}

std::string Describe(const SmootherProblem& p, const SolveForm& form) {
  if (p.gauge() == GaugeMode::kFixed) return "first position and yaw held (their variance is zero)";
  std::string by;
  for (FactorKind kind : kAllFactorKinds) {
    if (IsAbsolute(kind) && !p.factors(kind).empty()) by += (by.empty() ? "" : ", ") + ToString(kind);
  }
  const int unfixed = static_cast<int>(form.unfixed_gauge.cols());
  if (by.empty()) return "minimum-norm (pseudo-inverse): translation x, y, z and yaw carry no variance";
  std::string text = "fixed by " + by + " (the covariance of the problem as posed)";
  if (unfixed > 0) {
    text = "fixed by " + by + " except " + std::to_string(unfixed) +
           " gauge direction(s) they leave free, minimum-norm (no variance) along those";
  }
  return text;
}

}  // namespace

std::string CovarianceGauge(SmootherProblem* p) {
  internal::SolveForm form;
  internal::BuildSolveForm(p, &form);
  return Describe(*p, form);
}

StatusOr<MarginalCovariances> ComputeMarginalCovariances(SmootherProblem* p, int num_threads,
                                                         const CrossCovarianceOptions& options,
                                                         NoiseConsistency* noise) {
  StatusOr<std::unique_ptr<InformationAtSolution>> info = InformationAtSolution::Compute(p, num_threads);
  if (!info.ok()) return Status::Error("covariance: " + info.status().message());
  StatusOr<MarginalCovariances> out = internal::MarginalCovariancesAt(p, *info.value(), options, noise);
  if (out.ok()) out.value().seconds += info.value()->seconds();
  return out;
}

namespace internal {

// The seconds reported: those of the mapping and the blocks, not of the
// factorization `info` already holds (ComputeMarginalCovariances adds it).
StatusOr<MarginalCovariances> MarginalCovariancesAt(SmootherProblem* p, const InformationAtSolution& info,
                                                    const CrossCovarianceOptions& options, NoiseConsistency* noise) {
  const auto start = std::chrono::steady_clock::now();
  const SolveForm& form = info.form();
  const Layout& c = info.layout();
  const SelectedInverse& S = info.S();
  const GaugeMap map(p, form, c, S);

  MarginalCovariances out;
  for (int k = 0; k < p->num_keyframes(); ++k) {
    const std::vector<int>& cols = c.state[static_cast<std::size_t>(k)];
    out.states.push_back(map.Map(Embedded(S, cols), cols, map.StateA(k), cols, map.StateA(k)));
  }
  for (const std::vector<int>& cols : c.bias) {
    out.biases.push_back(map.Map(Embedded(S, cols), cols, map.BiasA(), cols, map.BiasA()));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    const std::vector<int>& cols = c.landmark[static_cast<std::size_t>(l)];
    out.landmarks.push_back(map.Map(Embedded(S, cols), cols, map.LandmarkA(l), cols, map.LandmarkA(l)));
  }
  if (!options.cross_landmarks.empty()) {
    if (Status s = FillCrossCovariances(*p, c, S, map, options.cross_landmarks, &out); !s.ok()) return s;
  }
  out.gauge = Describe(*p, form);
  out.shift = info.shift();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (noise != nullptr) {
    const auto fit_start = std::chrono::steady_clock::now();
    *noise = FitNoise(*p, info, options.noise_excluded);
    noise->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
  }
  if (out.shift > 0.0) {
    char note[320];
    std::snprintf(note, sizeof(note),
                  "the information matrix is singular in double precision (condition beyond 1/eps in its weakest "
                  "directions); computed for A + %.0e I in unit-column scaling, so the variances of directions "
                  "with less information than that are capped: lower bounds",
                  out.shift);
    out.note = note;
  }
  return out;
}

}  // namespace internal

}  // namespace obslam
