#include "obslam/solver/refine.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace obslam {

namespace {
double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

StatusOr<RefineResult> Refine(const Dataset& dataset, const RefineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RefineResult r;
  StatusOr<std::unique_ptr<SmootherProblem>> built = SmootherProblem::Build(dataset, options.smoother);
  if (!built.ok()) return built.status();
  r.problem = std::move(built).value();
  r.build_s = Since(start);
  r.solve = Solve(options.smoother, r.problem.get());
  if (options.covariance && r.solve.converged) {
    StatusOr<MarginalCovariances> cov = ComputeMarginalCovariances(r.problem.get(), options.smoother.num_threads);
    if (cov.ok()) {
      r.covariances = std::move(cov).value();
    } else {
      r.covariance_error = cov.status().message();
    }
  }

  const SmootherProblem& p = *r.problem;
  if (p.dropped_observations() > 0) {
    char text[200];
    std::snprintf(text, sizeof(text),
                  "%d observations and position fixes outside the IMU log (%.3f-%.3f s) were left out, from %.3f "
                  "to %.3f s",
                  p.dropped_observations(), ToSeconds(dataset.imu.front().t_ns), ToSeconds(dataset.imu.back().t_ns),
                  ToSeconds(p.dropped_from()), ToSeconds(p.dropped_to()));
    r.warnings.push_back(text);
  }
  r.wall_time_s = Since(start);
  return r;
}

TrajectoryEstimate RefineResult::Estimate() const {
  TrajectoryEstimate e;
  const SmootherProblem& p = *problem;
  for (int k = 0; k < p.num_keyframes(); ++k) {
    e.t_ns.push_back(p.keyframe_time(k));
    e.states.push_back(p.State(k));
  }
  for (int l = 0; l < p.num_landmarks(); ++l) e.landmarks.push_back({p.landmark_id(l), p.Landmark(l), p.landmark_known(l)});
  if (p.bias_mode() != BiasMode::kNone) {
    for (int k = 0; k < p.num_keyframes(); ++k) e.biases.push_back(p.Biases(k));
  }
  if (covariances) {
    e.covariances = covariances->states;
    e.landmark_covariances = covariances->landmarks;
    if (p.bias_mode() != BiasMode::kNone) {
      const bool per_keyframe = p.bias_mode() == BiasMode::kRandomWalk;
      for (int k = 0; k < p.num_keyframes(); ++k) {
        e.bias_covariances.push_back(covariances->biases[per_keyframe ? static_cast<std::size_t>(k) : 0]);
      }
    }
  }
  return e;
}

}  // namespace obslam
