#include "obslam/solver/batch_smoother.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <algorithm>
#include <cstdio>
#include <vector>
#include <memory>

#include <ceres/iteration_callback.h>
#include <ceres/solver.h>

#include "obslam/solver/imu_factor.h"
#include "obslam/solver/nav_state_block.h"
#include "filter_initialization.h"
#include "inertial_alignment.h"
#include "solve_form.h"

namespace obslam {

namespace {

constexpr double kAlignmentWindowS = 10.0;
// Below this mean cost per residual (half of 5 sigma squared) the estimate
// is close enough for the whole problem at once.
constexpr double kWellInitializedMeanCost = 12.5;

// Stops once a successful step lowers the cost by less than
// SmootherOptions::negligible_cost_change (chi-square / 2; at its default
// 1e-6 the estimate then moves by a few thousandths of a standard deviation
// along the step) and by less than 1e-6 of it: weakly
// fixed directions (yaw held by a loose prior over kilometres) otherwise take
// many iterations of such steps before Ceres' relative tolerance is met. Noise-free
// problems, whose cost goes to zero, are left to the relative tolerances.
//
// Also once the next step is forecast to lower it by less than
// SmootherOptions::forecast_cost_change and 1e-6 of it: a successful
// undamped step's model error, |actual - predicted decrease| with the
// predicted decrease that of the Gauss-Newton model Ceres' step minimised,
// is what the linearisation missed, and the next step recovers about that
// much (EuRoC V1_02, refine's solves: forecasts 5.3e3, 1.6e-2 and 9.5e-4
// where the next steps lowered the cost by 5.2e3, 8.1e-3 and 2.3e-5). That
// saves the step, one factorization, that only confirmed convergence. To
// second order, with S = sum_i r_i d2r_i the curvature Gauss-Newton leaves
// out, the model error is delta^T S delta / 2 and the next decrease
// (S delta)^T A^{-1} (S delta) / 2: they can differ (an indefinite S cancels
// in the first), so it is a forecast, for solves whose Gauss-Newton decrease
// is checked next. A damped step (radius below
// kUndampedRadius: after rejected steps) can leave most of its decrease with
// a model error near 0, so only undamped ones forecast.
// Also prints Ceres' per-iteration line when asked.
class IterationControl final : public ceres::IterationCallback {
 public:
  IterationControl(bool progress, double negligible_cost_change, double forecast_cost_change)
      : progress_(progress),
        negligible_cost_change_(negligible_cost_change),
        forecast_cost_change_(forecast_cost_change) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (progress_) {
      std::fprintf(stderr, "refine: iteration %3d  cost %.6e  |dcost| %.2e  |gradient| %.2e  |step| %.2e  "
                   "trust region %.1e  %.3f s\n",
                   s.iteration, s.cost, s.cost_change, s.gradient_max_norm, s.step_norm,
                   s.trust_region_radius, s.cumulative_time_in_seconds);
    }
    if (s.iteration == 0 || !s.step_is_successful) return ceres::SOLVER_CONTINUE;
    const double relative = 1e-6 * s.cost;
    if (s.cost_change < negligible_cost_change_ && s.cost_change < relative) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    const bool forecast = s.relative_decrease > 0.0 && std::isfinite(s.relative_decrease) &&
                          s.trust_region_radius >= kUndampedRadius;
    const double model_error = forecast ? std::abs(s.cost_change / s.relative_decrease - s.cost_change) : kInf;
    if (model_error < forecast_cost_change_ && model_error < relative) {
      stopped_on_forecast_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  // Whether the stop was on the forecast, not on the step's own decrease.
  bool stopped_on_forecast() const { return stopped_on_forecast_; }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  // The radius after a successful step, at most 3 times the one it was taken
  // with: steps from 1e20 (CeresOptions) on, Gauss-Newton's to rounding.
  static constexpr double kUndampedRadius = 3e19;
  bool progress_;
  double negligible_cost_change_;
  double forecast_cost_change_;
  bool stopped_on_forecast_ = false;
};

ceres::Solver::Options CeresOptions(const SmootherOptions& options) {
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
  // Ceres regularises the Jacobi-scaled normal equations with diag(J^T J) /
  // radius, about I / radius. A long flight's weakest directions (heading and
  // altitude drift, weakly fixed by a loose prior over kilometres) have scaled
  // curvature down to 1e-17, so any radius below ~1e18 damps them: LM then
  // converges along them linearly, at ratio mu / (lambda + mu) per iteration,
  // while the radius grows at most threefold per step (1,200 s flight: 29
  // iterations from 1e12 against 5 from 1e20). The problems are nearly linear
  // once initialised, so the first steps are Gauss-Newton; rejected steps
  // shrink the radius by 2, then 4, 8, ... (seven take 1e20 to 1e12), so a
  // poor start falls back to damped steps.
  o.initial_trust_region_radius = 1e20;
  o.max_trust_region_radius = 1e32;
  return o;
}

void SetLinearSolver(const SmootherOptions& options, const SmootherProblem& p, const internal::SolveForm& form,
                     ceres::Solver::Options* o) {
  const bool pixels = p.dataset().config.camera.model == CameraModel::kPinhole;
  if (options.linear_solver == LinearSolver::kSparseSchur || (options.linear_solver == LinearSolver::kAuto && pixels)) {
    o->linear_solver_type = ceres::SPARSE_SCHUR;
    // Landmarks first (eliminated), then states, biases and the gauge.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    std::vector<double*> blocks;
    form.problem.GetParameterBlocks(&blocks);
    for (double* b : blocks) ordering->AddElementToGroup(b, p.LandmarkOf(b) >= 0 || form.IsInverseDepth(b) ? 0 : 1);
    o->linear_solver_ordering = ordering;
  } else {
    o->linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  }
}

// Solves growing windows of the flight from its start before the whole
// problem: the first window_s seconds, then windows twice as long each time,
// each one's new part predicted by the IMU from the last solution. A bad
// initial state leaves the INS alone kilometres off after 100 s, far outside
// the region where Gauss-Newton converges quickly against IMU factors this
// stiff; each window starts close to its optimum, and the geometric growth
// keeps the total work about twice that of one solve. (Sliding windows with
// the earlier states held do not work: the held states' errors are carried on
// by the stiff IMU factors.)
//
// Pixel tracks, whose landmarks are triangulated from the prediction, need
// windows that grow more slowly and more iterations per window (EuRoC V1_02
// stereo, exact start: growing 4x, the 16 s window's prediction puts
// landmarks behind the cameras; growing 1.5x from 2 s with 60 iterations, the
// windows converge).
constexpr int kWindowIterations = 20;
constexpr double kPixelWindowGrowth = 1.5;
constexpr double kPixelInitialWindowS = 2.0;
constexpr int kPixelWindowIterations = 60;
constexpr double kPixelMaxWindowStepS = 3.0;

void InitializeInWindows(const SmootherOptions& options, SmootherProblem* p, SolveReport* report) {
  const int K = p->num_keyframes();
  const TimeNs t0 = p->keyframe_time(0);
  int windows = 0;
  const bool pixels = p->dataset().config.camera.model == CameraModel::kPinhole;
  const double growth = pixels ? std::min(options.window_growth, kPixelWindowGrowth) : options.window_growth;
  const double first = pixels ? std::min(options.initial_window_s, kPixelInitialWindowS) : options.initial_window_s;
  const int iterations = pixels ? kPixelWindowIterations : kWindowIterations;
  const double max_step_s = pixels ? kPixelMaxWindowStepS : std::numeric_limits<double>::infinity();
  for (double window_s = first;; window_s = std::min(window_s * growth, window_s + max_step_s)) {
    int end = 0;
    while (end < K && p->keyframe_time(end) <= t0 + FromSeconds(window_s)) ++end;
    if (end >= K) return;
    internal::SolveForm form;
    internal::BuildSolveForm(p, &form, end, options.pixel_landmarks);
    ceres::Solver::Options o = CeresOptions(options);
    SetLinearSolver(options, *p, form, &o);
    o.max_num_iterations = iterations;
    o.function_tolerance = 1e-6;
    ceres::Solver::Summary summary;
    ceres::Solve(o, &form.problem, &summary);
    internal::ApplyGauge(&form, p);
    p->PredictFrom(end - 1);
    // Tracks the earlier estimate could not triangulate join now.
    if (pixels && p->untriangulated_tracks() > 0) {
      const int before = p->num_landmarks();
      if (Status s = p->Retriangulate(); !s.ok()) {
        report->warnings.push_back("initialisation: re-triangulating the pixel tracks failed: " + s.message());
      } else if (options.progress && p->num_landmarks() != before) {
        std::fprintf(stderr, "refine: %d landmarks triangulated from the estimate (were %d)\n", p->num_landmarks(),
                     before);
      }
    }
    ++windows;
    report->initialization_iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (options.progress) {
      std::fprintf(stderr, "refine: initialising over %.1f s (%d keyframes): cost %.3e -> %.3e in %zu iterations\n",
                   window_s, end, summary.initial_cost, summary.final_cost, summary.iterations.size() - 1);
    }
  }
}

// Half the mean squared whitened residual at the current estimate.
double MeanCost(SmootherProblem* p) {
  double cost = 0.0;
  p->problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
  return cost / std::max(1, p->problem().NumResiduals());
}

}  // namespace

SolveReport Solve(const SmootherOptions& options, SmootherProblem* p) {
  const auto start = std::chrono::steady_clock::now();
  SolveReport r;
  // Pixel tracks are triangulated from the trajectory they start at, so a
  // drifting INS fits its own landmarks and its mean cost does not show the
  // drift: their INS start is always initialised (a 30 s stereo corridor from
  // a prior draw, pixel_scale: 15 iterations from the INS, 4 from the filter).
  const bool pixels = p->dataset().config.camera.model == CameraModel::kPinhole;
  const bool poor = MeanCost(p) > kWellInitializedMeanCost || (pixels && p->ins_estimate());
  if (options.initialization != SmootherInitialization::kNone && poor) {
    std::string note = "filter initialisation off";
    const bool filtered = options.initialization == SmootherInitialization::kFilter &&
                          internal::InitializeFromFilter(p, &note, &r.warnings);
    r.initialization = filtered ? SmootherInitialization::kFilter : SmootherInitialization::kWindows;
    r.initialization_note = (filtered ? "" : "windows: ") + note;
    if (options.progress) std::fprintf(stderr, "refine: %s\n", r.initialization_note.c_str());
    // Pixel tracks: the problem's tracks were triangulated from the INS;
    // triangulate them all again from the filtered trajectory.
    if (filtered && pixels) {
      if (Status s = p->Retriangulate(); !s.ok()) {
        r.warnings.push_back("filter initialisation: re-triangulating the pixel tracks failed: " + s.message());
      }
    }
  }
  if (r.initialization == SmootherInitialization::kWindows) {
    r.aligned = internal::AlignWithLandmarks(p, kAlignmentWindowS);
    if (options.progress) {
      std::fprintf(stderr, "refine: %s\n", r.aligned ? "tilt and velocity aligned with the first landmark observations"
                                                    : "no alignment (too few early observations)");
    }
    if (MeanCost(p) > kWellInitializedMeanCost) InitializeInWindows(options, p, &r);
  }
  r.initialization_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  internal::SolveForm form;
  internal::BuildSolveForm(p, &form, -1, options.pixel_landmarks);
  ceres::Solver::Options o = CeresOptions(options);
  SetLinearSolver(options, *p, form, &o);
  IterationControl control(options.progress, options.negligible_cost_change, options.forecast_cost_change);
  o.callbacks.push_back(&control);

  ceres::Solver::Summary summary;
  ceres::Solve(o, &form.problem, &summary);
  internal::ApplyGauge(&form, p);
  p->set_ins_estimate(false);

  r.converged = summary.termination_type == ceres::CONVERGENCE ||
                summary.termination_type == ceres::USER_SUCCESS;
  if (summary.termination_type == ceres::USER_SUCCESS) {  // IterationControl stopped it
    char reason[160];
    std::snprintf(reason, sizeof(reason),
                  "CONVERGENCE: the %s the cost (chi-square / 2) by less than %g and 1e-6 of it",
                  control.stopped_on_forecast() ? "next step, forecast from the last one's model error, lowers"
                                                : "last step lowered",
                  control.stopped_on_forecast() ? options.forecast_cost_change : options.negligible_cost_change);
    r.termination = reason;
  } else {
    r.termination = ceres::TerminationTypeToString(summary.termination_type) + std::string(": ") + summary.message;
  }
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.parameters = summary.num_effective_parameters;
  r.residuals = summary.num_residuals;
  r.linear_solver = ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
  r.total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.evaluation_s = summary.residual_evaluation_time_in_seconds + summary.jacobian_evaluation_time_in_seconds;
  r.linear_solver_s = summary.linear_solver_time_in_seconds;
  r.brief = summary.BriefReport();
  return r;
}

}  // namespace obslam
