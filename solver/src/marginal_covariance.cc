#include "obslam/solver/marginal_covariance.h"

#include <chrono>
#include <cstdio>
#include <numeric>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include "obslam/solver/gauge_transform.h"
#include "selected_inverse.h"
#include "solve_form.h"

namespace obslam {

namespace {

// Column layout of the solve form's Jacobian: each free block's tangent
// columns, in the order states, biases, gauge, landmarks.
struct Columns {
  std::vector<double*> blocks;
  std::vector<int> offset;  // per block
  std::vector<int> size;    // tangent size per block
  int total = 0;
  int Add(const ceres::Problem& problem, double* b) {
    blocks.push_back(b);
    offset.push_back(total);
    const int s = problem.ParameterBlockTangentSize(b);
    size.push_back(s);
    total += s;
    return static_cast<int>(blocks.size()) - 1;
  }
  std::vector<int> Indices(int block) const {
    std::vector<int> out(static_cast<std::size_t>(size[static_cast<std::size_t>(block)]));
    std::iota(out.begin(), out.end(), offset[static_cast<std::size_t>(block)]);
    return out;
  }
};

// The 9 columns of a state in full coordinates (dp, dv, psi): for a first state
// whose position and yaw are held, -1 marks the held columns.
std::vector<int> FullStateColumns(const Columns& c, int block, bool held_first) {
  std::vector<int> out(9, -1);
  const int o = c.offset[static_cast<std::size_t>(block)];
  if (!held_first) {
    for (int i = 0; i < 9; ++i) out[static_cast<std::size_t>(i)] = o + i;
  } else {
    const int free[5] = {3, 4, 5, 6, 7};
    for (int i = 0; i < 5; ++i) out[static_cast<std::size_t>(free[i])] = o + i;
  }
  return out;
}

// S restricted to (a, b) with -1 entries (held coordinates) as zero rows/cols.
Eigen::MatrixXd Embedded(const internal::SelectedInverse& S, const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> ra, rb;
  for (int i : a) if (i >= 0) ra.push_back(i);
  for (int j : b) if (j >= 0) rb.push_back(j);
  const Eigen::MatrixXd compact = S.Block(ra, rb);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(a.size()), static_cast<Eigen::Index>(b.size()));
  int ci = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] < 0) continue;
    int cj = 0;
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (b[j] < 0) continue;
      out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = compact(ci, cj++);
    }
    ++ci;
  }
  return out;
}

// Rows `index` (-1: zero) of a dense n x k matrix.
Eigen::MatrixXd Rows(const Eigen::MatrixXd& X, const std::vector<int>& index) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(index.size()), X.cols());
  for (std::size_t i = 0; i < index.size(); ++i) {
    if (index[i] >= 0) out.row(static_cast<Eigen::Index>(i)) = X.row(index[i]);
  }
  return out;
}

}  // namespace

std::string CovarianceGauge(const SmootherProblem& p) {
  switch (p.gauge()) {
    case GaugeMode::kPrior:
      return "prior on the first state (the covariance of the problem as posed)";
    case GaugeMode::kFixed:
      return "first position and yaw held (their variance is zero)";
    case GaugeMode::kFree:
      break;
  }
  if (!p.has_absolute_factors()) {
    return "minimum-norm (pseudo-inverse): translation x, y, z and yaw carry no variance";
  }
  return p.factors().position_fix.empty() ? "fixed by the surveyed landmarks" : "fixed by the position fixes";
}

StatusOr<MarginalCovariances> ComputeMarginalCovariances(SmootherProblem* p, int num_threads,
                                                         const CrossCovarianceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  internal::SolveForm form;
  internal::BuildSolveForm(p, &form);
  const ceres::Problem& problem = form.problem;
  // The first state's position and yaw are held (fixed gauge, or the solve
  // form of the prior and free gauges): its tangent has 5 dimensions.
  const bool held_first = problem.ParameterBlockTangentSize(p->state_block(0)) == 5;

  Columns c;
  std::vector<int> state_block(static_cast<std::size_t>(p->num_keyframes()));
  for (int k = 0; k < p->num_keyframes(); ++k) state_block[static_cast<std::size_t>(k)] = c.Add(problem, p->state_block(k));
  std::vector<int> bias_block(static_cast<std::size_t>(p->num_bias_blocks()), -1);
  for (int b = 0; b < p->num_bias_blocks(); ++b) {
    double* block = p->bias_block(p->bias_mode() == BiasMode::kRandomWalk ? b : 0);
    if (!problem.IsParameterBlockConstant(block)) bias_block[static_cast<std::size_t>(b)] = c.Add(problem, block);
  }
  const int gauge_block = form.with_gauge_block ? c.Add(problem, form.gauge) : -1;
  std::vector<int> landmark_block(static_cast<std::size_t>(p->num_landmarks()), -1);
  for (int l = 0; l < p->num_landmarks(); ++l) {
    if (!p->landmark_known(l)) landmark_block[static_cast<std::size_t>(l)] = c.Add(problem, p->landmark_block(l));
  }

  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = c.blocks;
  eval.num_threads = num_threads;
  ceres::CRSMatrix J;
  if (!const_cast<ceres::Problem&>(problem).Evaluate(eval, nullptr, nullptr, nullptr, &J)) {
    return Status::Error("covariance: the problem could not be evaluated at the solution");
  }
  // A long flight's weakest directions can fall below what the normal
  // equations resolve in double precision; then the smallest shift that
  // factors is used, and said.
  StatusOr<std::unique_ptr<internal::SelectedInverse>> inverse_or = internal::SelectedInverse::Compute(J);
  double shift = 0.0;
  for (double beta : {1e-15, 1e-14, 1e-13, 1e-12}) {
    if (inverse_or.ok()) break;
    inverse_or = internal::SelectedInverse::Compute(J, beta);
    shift = beta;
  }
  if (!inverse_or.ok()) return inverse_or.status();
  const internal::SelectedInverse& S = *inverse_or.value();

  MarginalCovariances out;
  std::vector<std::vector<int>> state_cols(static_cast<std::size_t>(p->num_keyframes()));
  for (int k = 0; k < p->num_keyframes(); ++k) {
    state_cols[static_cast<std::size_t>(k)] =
        FullStateColumns(c, state_block[static_cast<std::size_t>(k)], held_first && k == 0);
  }
  std::vector<std::vector<int>> landmark_cols(static_cast<std::size_t>(p->num_landmarks()), std::vector<int>(3, -1));
  for (int l = 0; l < p->num_landmarks(); ++l) {
    if (landmark_block[static_cast<std::size_t>(l)] >= 0) {
      landmark_cols[static_cast<std::size_t>(l)] = c.Indices(landmark_block[static_cast<std::size_t>(l)]);
    }
  }
  for (int k = 0; k < p->num_keyframes(); ++k) {
    const auto& cols = state_cols[static_cast<std::size_t>(k)];
    out.states.push_back(Embedded(S, cols, cols));
  }
  for (int b = 0; b < p->num_bias_blocks(); ++b) {
    const int block = bias_block[static_cast<std::size_t>(b)];
    out.biases.push_back(block < 0 ? Eigen::Matrix<double, 6, 6>::Zero().eval()
                                   : Eigen::Matrix<double, 6, 6>(S.Block(c.Indices(block), c.Indices(block))));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    const auto& cols = landmark_cols[static_cast<std::size_t>(l)];
    out.landmarks.push_back(Embedded(S, cols, cols));
  }

  // Gauge directions at the solution, in full coordinates: d x / d g.
  std::vector<Eigen::Matrix<double, 9, 4>> B_state;
  for (int k = 0; k < p->num_keyframes(); ++k) B_state.push_back(GaugeTransform::JacobianWrtGauge(p->State(k)));
  std::vector<Eigen::Matrix<double, 3, 4>> B_landmark;
  for (int l = 0; l < p->num_landmarks(); ++l) {
    Eigen::Matrix<double, 3, 4> B;
    B << Eigen::Matrix3d::Identity(), Eigen::Vector3d::UnitZ().cross(p->Landmark(l));
    B_landmark.push_back(B);
  }

  // The map from the solve form's covariance S to the world's, for any two
  // items a, b (states or landmarks) given their columns, gauge Jacobians B
  // and (free gauge) rows of N:
  //   prior  S_ab + B_a S_gb + S_ag B_b^T + B_a S_gg B_b^T   (X = S E_g)
  //   free   S_ab - N_a X_b^T - X_a N_b^T + N_a (N^T S N) N_b^T   (X = S N)
  //   fixed  S_ab.
  Eigen::MatrixXd X;            // S E_g (prior) or S N (free), rows in solve columns
  Eigen::MatrixXd NtSN, N;      // free
  Eigen::Matrix4d Sgg = Eigen::Matrix4d::Zero();
  std::vector<int> landmark_row(static_cast<std::size_t>(p->num_landmarks()), -1);  // rows of N (free)
  const bool prior_gauge = p->gauge() == GaugeMode::kPrior;
  const bool free_gauge = held_first && p->gauge() == GaugeMode::kFree;
  if (prior_gauge) {
    // x = G(g) x_shape at g = 0.
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(c.total, 4);
    E.block(c.offset[static_cast<std::size_t>(gauge_block)], 0, 4, 4).setIdentity();
    X = S.Solve(E);  // Cov(., g)
    Sgg = X.block(c.offset[static_cast<std::size_t>(gauge_block)], 0, 4, 4);
    for (int k = 0; k < p->num_keyframes(); ++k) {
      const Eigen::MatrixXd Sxg = Rows(X, state_cols[static_cast<std::size_t>(k)]);
      const auto& B = B_state[static_cast<std::size_t>(k)];
      out.states[static_cast<std::size_t>(k)] += B * Sxg.transpose() + Sxg * B.transpose() + B * Sgg * B.transpose();
    }
    for (int l = 0; l < p->num_landmarks(); ++l) {
      if (landmark_block[static_cast<std::size_t>(l)] < 0) continue;
      const Eigen::MatrixXd Smg = Rows(X, landmark_cols[static_cast<std::size_t>(l)]);
      const auto& B = B_landmark[static_cast<std::size_t>(l)];
      out.landmarks[static_cast<std::size_t>(l)] += B * Smg.transpose() + Smg * B.transpose() + B * Sgg * B.transpose();
    }
  } else if (free_gauge) {
    // Pseudo-inverse P S P; N orthonormal basis of the gauge directions over
    // the states and estimated landmarks (held coordinates included).
    int full = 9 * p->num_keyframes();
    for (int l = 0; l < p->num_landmarks(); ++l) {
      if (landmark_block[static_cast<std::size_t>(l)] >= 0) {
        landmark_row[static_cast<std::size_t>(l)] = full;
        full += 3;
      }
    }
    Eigen::MatrixXd G(full, 4);
    for (int k = 0; k < p->num_keyframes(); ++k) G.middleRows<9>(9 * k) = B_state[static_cast<std::size_t>(k)];
    for (int l = 0; l < p->num_landmarks(); ++l) {
      if (landmark_row[static_cast<std::size_t>(l)] >= 0) {
        G.middleRows<3>(landmark_row[static_cast<std::size_t>(l)]) = B_landmark[static_cast<std::size_t>(l)];
      }
    }
    N = Eigen::HouseholderQR<Eigen::MatrixXd>(G).householderQ() * Eigen::MatrixXd::Identity(full, 4);
    // X = S N in full coordinates: solve with N's rows on the free columns.
    Eigen::MatrixXd Nc = Eigen::MatrixXd::Zero(c.total, 4);
    const auto scatter = [&](const std::vector<int>& cols, int row0, Eigen::MatrixXd* target, const Eigen::MatrixXd& src) {
      for (std::size_t i = 0; i < cols.size(); ++i) {
        if (cols[i] >= 0) target->row(cols[i]) = src.row(row0 + static_cast<int>(i));
      }
    };
    for (int k = 0; k < p->num_keyframes(); ++k) scatter(state_cols[static_cast<std::size_t>(k)], 9 * k, &Nc, N);
    for (int l = 0; l < p->num_landmarks(); ++l) {
      if (landmark_row[static_cast<std::size_t>(l)] >= 0) {
        scatter(landmark_cols[static_cast<std::size_t>(l)], landmark_row[static_cast<std::size_t>(l)], &Nc, N);
      }
    }
    X = S.Solve(Nc);
    const Eigen::MatrixXd& Xc = X;
    NtSN = Nc.transpose() * Xc;
    const auto project = [&](const Eigen::MatrixXd& Sa, const Eigen::MatrixXd& Na, const Eigen::MatrixXd& Xa) {
      return Eigen::MatrixXd(Sa - Na * Xa.transpose() - Xa * Na.transpose() + Na * NtSN * Na.transpose());
    };
    for (int k = 0; k < p->num_keyframes(); ++k) {
      const auto& cols = state_cols[static_cast<std::size_t>(k)];
      out.states[static_cast<std::size_t>(k)] =
          project(out.states[static_cast<std::size_t>(k)], N.middleRows<9>(9 * k), Rows(Xc, cols));
    }
    for (int l = 0; l < p->num_landmarks(); ++l) {
      if (landmark_row[static_cast<std::size_t>(l)] < 0) continue;
      out.landmarks[static_cast<std::size_t>(l)] =
          project(out.landmarks[static_cast<std::size_t>(l)], N.middleRows<3>(landmark_row[static_cast<std::size_t>(l)]),
                  Rows(Xc, landmark_cols[static_cast<std::size_t>(l)]));
    }
  }
  if (!options.cross_landmarks.empty()) {
    // Cov(., m_l) in the solve form: S E_l, then mapped item by item.
    const auto world = [&](const Eigen::MatrixXd& S_ab, const std::vector<int>& cols_a, const Eigen::MatrixXd& B_a,
                           const Eigen::MatrixXd& N_a, const std::vector<int>& cols_b, const Eigen::MatrixXd& B_b,
                           const Eigen::MatrixXd& N_b) -> Eigen::MatrixXd {
      if (prior_gauge) {
        const Eigen::MatrixXd Sag = Rows(X, cols_a), Sbg = Rows(X, cols_b);
        return S_ab + B_a * Sbg.transpose() + Sag * B_b.transpose() + B_a * Sgg * B_b.transpose();
      }
      if (free_gauge) {
        return S_ab - N_a * Rows(X, cols_b).transpose() - Rows(X, cols_a) * N_b.transpose() +
               N_a * NtSN * N_b.transpose();
      }
      return S_ab;
    };
    const auto landmark_N = [&](int l) {
      return free_gauge && landmark_row[static_cast<std::size_t>(l)] >= 0
                 ? Eigen::MatrixXd(N.middleRows<3>(landmark_row[static_cast<std::size_t>(l)]))
                 : Eigen::MatrixXd(Eigen::MatrixXd::Zero(3, 4));
    };
    const std::size_t L = options.cross_landmarks.size();
    out.state_landmark.assign(L, {});
    out.landmark_landmark = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(L), 3 * static_cast<Eigen::Index>(L));
    for (std::size_t i = 0; i < L; ++i) {
      const int l = options.cross_landmarks[i];
      if (l < 0 || l >= p->num_landmarks()) return Status::Error("covariance: no landmark slot " + std::to_string(l));
      const auto& cols_l = landmark_cols[static_cast<std::size_t>(l)];
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(c.total, 3);
      for (int j = 0; j < 3; ++j) {
        if (cols_l[static_cast<std::size_t>(j)] >= 0) E(cols_l[static_cast<std::size_t>(j)], j) = 1.0;
      }
      const Eigen::MatrixXd Y = S.Solve(E);
      const Eigen::MatrixXd Yl = Rows(Y, cols_l);  // zero columns where held
      Eigen::MatrixXd Sl = Eigen::MatrixXd::Zero(c.total, 3);
      for (int j = 0; j < 3; ++j) {
        if (cols_l[static_cast<std::size_t>(j)] >= 0) Sl.col(j) = Y.col(j);
      }
      for (int k = 0; k < p->num_keyframes(); ++k) {
        const auto& cols_k = state_cols[static_cast<std::size_t>(k)];
        const Eigen::MatrixXd N_k = free_gauge ? Eigen::MatrixXd(N.middleRows<9>(9 * k)) : Eigen::MatrixXd::Zero(9, 4);
        out.state_landmark[i].push_back(world(Rows(Sl, cols_k), cols_k, B_state[static_cast<std::size_t>(k)], N_k, cols_l,
                                              B_landmark[static_cast<std::size_t>(l)], landmark_N(l)));
      }
      for (std::size_t i2 = 0; i2 < L; ++i2) {
        const int l2 = options.cross_landmarks[i2];
        const auto& cols_l2 = landmark_cols[static_cast<std::size_t>(l2)];
        out.landmark_landmark.block<3, 3>(3 * static_cast<Eigen::Index>(i2), 3 * static_cast<Eigen::Index>(i)) =
            world(Rows(Sl, cols_l2), cols_l2, B_landmark[static_cast<std::size_t>(l2)], landmark_N(l2), cols_l,
                  B_landmark[static_cast<std::size_t>(l)], landmark_N(l));
      }
    }
  }
  out.gauge = CovarianceGauge(*p);
  out.shift = shift;
  if (shift > 0.0) {
    char note[320];
    std::snprintf(note, sizeof(note),
                  "the information matrix is singular in double precision (condition beyond 1/eps in its weakest "
                  "directions); computed for A + %.0e I in unit-column scaling, so the variances of directions "
                  "with less information than that are capped: lower bounds",
                  shift);
    out.note = note;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace obslam
