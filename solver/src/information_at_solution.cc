#include "information_at_solution.h"

#include <chrono>
#include <limits>
#include <utility>

#include "obslam/solver/nav_state_manifold.h"

namespace obslam::internal {

namespace {

// Appends b's tangent columns to c; returns b's full-tangent columns.
std::vector<int> AddColumns(const ceres::Problem& problem, double* b, int full_size, Layout* c) {
  std::vector<int> cols(static_cast<std::size_t>(full_size), -1);
  if (problem.IsParameterBlockConstant(b)) return cols;
  c->blocks.push_back(b);
  const auto* nav = dynamic_cast<const NavStateManifold*>(problem.GetManifold(b));
  const int tangent = problem.ParameterBlockTangentSize(b);
  for (int i = 0; i < tangent; ++i) {
    const int full = nav != nullptr ? nav->free_directions()[static_cast<std::size_t>(i)] : i;
    cols[static_cast<std::size_t>(full)] = c->columns + i;
  }
  c->columns += tangent;
  return cols;
}

Layout MakeLayout(SmootherProblem* p, const SolveForm& form) {
  const ceres::Problem& problem = form.problem;
  Layout c;
  for (int k = 0; k < p->num_keyframes(); ++k) c.state.push_back(AddColumns(problem, p->state_block(k), 9, &c));
  for (int b = 0; b < p->num_bias_blocks(); ++b) c.bias.push_back(AddColumns(problem, p->bias_block(b), 6, &c));
  if (form.with_gauge_block) {
    const std::vector<int> g = AddColumns(problem, const_cast<double*>(form.gauge), form.gauge_spec.size, &c);
    for (int col : g) {
      if (col >= 0) c.gauge.push_back(col);
    }
  }
  for (int l = 0; l < p->num_landmarks(); ++l) c.landmark.push_back(AddColumns(problem, p->landmark_block(l), 3, &c));
  return c;
}

// Every parameter block of p, concatenated in p's order.
std::vector<double> Values(const SmootherProblem& p) {
  std::vector<double*> blocks;
  p.problem().GetParameterBlocks(&blocks);
  std::vector<double> values;
  for (double* b : blocks) values.insert(values.end(), b, b + p.problem().ParameterBlockSize(b));
  return values;
}

// The solve form's residual blocks, kind after kind: J's row order.
std::vector<ceres::ResidualBlockId> ResidualsByKind(const SolveForm& form) {
  std::vector<ceres::ResidualBlockId> ids;
  for (const auto& kind : form.factors) ids.insert(ids.end(), kind.begin(), kind.end());
  return ids;
}

}  // namespace

StatusOr<std::unique_ptr<InformationAtSolution>> InformationAtSolution::Compute(SmootherProblem* p, int num_threads) {
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<InformationAtSolution> info(new InformationAtSolution());
  info->form_ = std::make_unique<SolveForm>();
  BuildSolveForm(p, info->form_.get());
  info->layout_ = MakeLayout(p, *info->form_);
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = info->layout_.blocks;
  eval.residual_blocks = ResidualsByKind(*info->form_);
  eval.num_threads = num_threads;
  if (!info->form_->problem.Evaluate(eval, &info->cost_, &info->residuals_, nullptr, &info->J_)) {
    return Status::Error("the problem could not be evaluated at the solution");
  }
  StatusOr<std::unique_ptr<SelectedInverse>> S = SelectedInverse::ComputeWithSmallestShift(info->J_, &info->shift_);
  if (!S.ok()) return S.status();
  info->S_ = std::move(S).value();
  info->problem_ = p;
  info->parameter_blocks_ = p->problem().NumParameterBlocks();
  info->residual_blocks_ = p->problem().NumResidualBlocks();
  info->values_ = Values(*p);
  info->seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return info;
}

double InformationAtSolution::GaussNewtonDecrease() const {
  if (shift_ > 0.0) return std::numeric_limits<double>::infinity();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(J_.num_cols, 1);
  for (int i = 0; i < J_.num_rows; ++i) {
    for (int k = J_.rows[i]; k < J_.rows[i + 1]; ++k) {
      g(J_.cols[k], 0) += J_.values[k] * residuals_[static_cast<std::size_t>(i)];
    }
  }
  return 0.5 * g.col(0).dot(S_->Solve(g).col(0));
}

bool InformationAtSolution::IsAt(const SmootherProblem& p) const {
  return &p == problem_ && p.problem().NumParameterBlocks() == parameter_blocks_ &&
         p.problem().NumResidualBlocks() == residual_blocks_ && Values(p) == values_;
}

}  // namespace obslam::internal
