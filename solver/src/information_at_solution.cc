#include "information_at_solution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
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

Eigen::VectorXd InformationAtSolution::Gradient() const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(J_.num_cols);
  for (int i = 0; i < J_.num_rows; ++i) {
    for (int k = J_.rows[i]; k < J_.rows[i + 1]; ++k) g(J_.cols[k]) += J_.values[k] * residuals_[static_cast<std::size_t>(i)];
  }
  return g;
}

double InformationAtSolution::GaussNewtonDecrease() const {
  if (shift_ > 0.0) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd g = Gradient();
  return 0.5 * g.dot(S_->Solve(g).col(0));
}

StatusOr<double> InformationAtSolution::TakeGaussNewtonStep(SmootherProblem* problem) {
  if (!IsAt(*problem)) return Status::Error("the information does not hold at this problem's values");
  if (shift_ > 0.0) return Status::Error("the information factored only with a shift: no Gauss-Newton step");
  const Eigen::VectorXd delta = -S_->Solve(Gradient()).col(0);
  ceres::Problem& solved = form_->problem;
  std::vector<double> moved;
  int column = 0;
  for (double* b : layout_.blocks) {
    moved.resize(static_cast<std::size_t>(solved.ParameterBlockSize(b)));
    const ceres::Manifold* manifold = solved.GetManifold(b);
    if (manifold != nullptr) {
      if (!manifold->Plus(b, delta.data() + column, moved.data())) {
        Restore(problem);
        return Status::Error("the Gauss-Newton step left a parameter block's manifold");
      }
    } else {
      for (std::size_t i = 0; i < moved.size(); ++i) moved[i] = b[i] + delta(column + static_cast<int>(i));
    }
    std::copy(moved.begin(), moved.end(), b);
    column += solved.ParameterBlockTangentSize(b);
  }
  ApplyGauge(form_.get(), problem);
  double cost = 0.0;
  ceres::Problem::EvaluateOptions eval;
  eval.residual_blocks = ResidualsByKind(*form_);
  if (!solved.Evaluate(eval, &cost, nullptr, nullptr, nullptr) || !std::isfinite(cost)) {
    Restore(problem);
    return Status::Error("the problem could not be evaluated at the Gauss-Newton step");
  }
  return cost;
}

bool InformationAtSolution::Restore(SmootherProblem* problem) {
  if (problem != problem_ || problem->problem().NumParameterBlocks() != parameter_blocks_) return false;
  std::vector<double*> blocks;
  problem->problem().GetParameterBlocks(&blocks);
  std::size_t size = 0;
  for (double* b : blocks) size += static_cast<std::size_t>(problem->problem().ParameterBlockSize(b));
  if (size != values_.size()) return false;
  const double* value = values_.data();
  for (double* b : blocks) {
    const int n = problem->problem().ParameterBlockSize(b);
    std::copy(value, value + n, b);
    value += n;
  }
  std::fill(form_->gauge, form_->gauge + form_->gauge_spec.size, 0.0);
  return true;
}

bool InformationAtSolution::IsAt(const SmootherProblem& p) const {
  return &p == problem_ && p.problem().NumParameterBlocks() == parameter_blocks_ &&
         p.problem().NumResidualBlocks() == residual_blocks_ && Values(p) == values_;
}

}  // namespace obslam::internal
