#include "obslam/solver/batch_smoother.h"

#include <cstdio>
#include <memory>

#include <set>
#include <vector>

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include "obslam/solver/gauge_transform.h"
#include "obslam/solver/nav_state_block.h"
#include "obslam/solver/nav_state_manifold.h"

namespace obslam {

namespace {

class ProgressCallback final : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    std::fprintf(stderr, "refine: iteration %3d  cost %.6e  |dcost| %.2e  |gradient| %.2e  |step| %.2e  "
                 "trust region %.1e  %.3f s\n",
                 s.iteration, s.cost, s.cost_change, s.gradient_max_norm, s.step_norm,
                 s.trust_region_radius, s.cumulative_time_in_seconds);
    return ceres::SOLVER_CONTINUE;
  }
};

// The problem as Ceres solves it, sharing the parameter memory of the problem
// as posed. The data fix the shape of the solution but not its gauge
// (gauge_transform.h): in the as-posed prior gauge the gauge directions are
// held only by the prior (information ~1) against IMU factors of information
// ~1e12, which leaves the normal equations too ill-conditioned to converge.
// So the first keyframe's position and yaw are held, and with a prior the
// gauge becomes the explicit block g seen by the prior (and the absolute
// factors) alone; afterwards G(g) is applied to the states and landmarks. The
// optimum is the same point.
struct SolveForm {
  ceres::Problem problem;
  std::vector<std::unique_ptr<ceres::CostFunction>> wrappers;
  std::unique_ptr<NavStateManifold> held_first;
  double gauge[4] = {0.0, 0.0, 0.0, 0.0};
  bool with_gauge_block = false;

  static ceres::Problem::Options Borrowing() {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    o.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }
  SolveForm() : problem(Borrowing()) {}
};

void BuildSolveForm(SmootherProblem* p, SolveForm* form) {
  const ceres::Problem& posed = p->problem();
  const bool hold_gauge = p->gauge() == GaugeMode::kPrior ||
                          (p->gauge() == GaugeMode::kFree && !p->has_absolute_factors());
  form->with_gauge_block = p->gauge() == GaugeMode::kPrior;
  std::set<ceres::ResidualBlockId> seen_through_gauge;
  if (form->with_gauge_block) {
    const SmootherProblem::Factors& f = p->factors();
    seen_through_gauge.insert(f.state_prior.begin(), f.state_prior.end());
    seen_through_gauge.insert(f.known_landmark.begin(), f.known_landmark.end());
  }
  std::vector<double*> blocks;
  posed.GetParameterBlocks(&blocks);
  double* first = p->state_block(0);
  for (double* b : blocks) {
    const ceres::Manifold* manifold = posed.GetManifold(b);
    if (b == first && hold_gauge) {
      form->held_first = std::make_unique<NavStateManifold>(
          std::array<bool, 9>{true, true, true, false, false, false, false, false, true});
      manifold = form->held_first.get();
    }
    form->problem.AddParameterBlock(b, posed.ParameterBlockSize(b), const_cast<ceres::Manifold*>(manifold));
    if (posed.IsParameterBlockConstant(b)) form->problem.SetParameterBlockConstant(b);
  }
  if (form->with_gauge_block) form->problem.AddParameterBlock(form->gauge, 4);
  std::vector<ceres::ResidualBlockId> residuals;
  posed.GetResidualBlocks(&residuals);
  for (ceres::ResidualBlockId id : residuals) {
    std::vector<double*> params;
    posed.GetParameterBlocksForResidualBlock(id, &params);
    const ceres::CostFunction* cost = posed.GetCostFunctionForResidualBlock(id);
    ceres::LossFunction* loss = const_cast<ceres::LossFunction*>(posed.GetLossFunctionForResidualBlock(id));
    if (seen_through_gauge.count(id) != 0) {
      form->wrappers.push_back(std::make_unique<GaugeTransformedCost>(cost));
      cost = form->wrappers.back().get();
      params.push_back(form->gauge);
    }
    form->problem.AddResidualBlock(const_cast<ceres::CostFunction*>(cost), loss, params);
  }
}

// Moves the solution by G(g): every state, every estimated landmark.
void ApplyGauge(const double* g, SmootherProblem* p) {
  const GaugeTransform G = GaugeTransform::FromBlock(g);
  for (int k = 0; k < p->num_keyframes(); ++k) {
    const NavStateBlock moved = ToBlock(G.Apply(p->State(k)));
    std::copy(moved.begin(), moved.end(), p->state_block(k));
  }
  for (int l = 0; l < p->num_landmarks(); ++l) {
    if (p->landmark_known(l)) continue;
    Eigen::Map<Eigen::Vector3d> m(p->landmark_block(l));
    m = G.Apply(Eigen::Vector3d(m));
  }
}

}  // namespace

SolveReport Solve(const SmootherOptions& options, SmootherProblem* p) {
  SolveForm form;
  BuildSolveForm(p, &form);
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.num_threads = options.num_threads;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  o.logging_type = ceres::SILENT;
  // The problems are nearly linear once the INS initialises them: start close to
  // Gauss-Newton rather than spend iterations growing the radius from 1e4.
  o.initial_trust_region_radius = 1e12;
  LinearSolver solver = options.linear_solver;
  if (solver == LinearSolver::kAuto) {
    solver = p->max_observations_per_landmark() > kMaxSchurObservationsPerLandmark
                 ? LinearSolver::kSparseNormalCholesky
                 : LinearSolver::kSparseSchur;
  }
  if (solver == LinearSolver::kSparseSchur) {
    o.linear_solver_type = ceres::SPARSE_SCHUR;
    // Landmarks first (eliminated), then states and biases.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (int l = 0; l < p->num_landmarks(); ++l) ordering->AddElementToGroup(p->landmark_block(l), 0);
    for (int k = 0; k < p->num_keyframes(); ++k) ordering->AddElementToGroup(p->state_block(k), 1);
    for (int k = 0; k < p->num_keyframes(); ++k) ordering->AddElementToGroup(p->bias_block(k), 1);
    if (form.with_gauge_block) ordering->AddElementToGroup(form.gauge, 1);
    o.linear_solver_ordering = ordering;
  } else {
    o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  }
  ProgressCallback progress;
  if (options.progress) o.callbacks.push_back(&progress);

  ceres::Solver::Summary summary;
  ceres::Solve(o, &form.problem, &summary);
  if (form.with_gauge_block) ApplyGauge(form.gauge, p);

  SolveReport r;
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.termination = ceres::TerminationTypeToString(summary.termination_type) + std::string(": ") + summary.message;
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.parameters = summary.num_effective_parameters;
  r.residuals = summary.num_residuals;
  r.linear_solver = ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
  r.total_s = summary.total_time_in_seconds;
  r.evaluation_s = summary.residual_evaluation_time_in_seconds + summary.jacobian_evaluation_time_in_seconds;
  r.linear_solver_s = summary.linear_solver_time_in_seconds;
  r.brief = summary.BriefReport();
  return r;
}

}  // namespace obslam
