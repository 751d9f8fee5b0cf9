#include "obslam/solver/refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace obslam {

namespace {
double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

constexpr const char* kBiasComponents[6] = {"b_a_x", "b_a_y", "b_a_z", "b_g_x", "b_g_y", "b_g_z"};

// RefineResult::bias_prior_share, and the warning naming the held components.
void ReportBiasesHeldByPrior(const SmootherProblem& p, const MarginalCovariances& c, RefineResult* r) {
  if (p.bias_mode() == BiasMode::kNone || c.biases.empty()) return;
  const BiasPriorSpec prior = p.dataset().config.bias_prior_or_default();
  std::array<double, 6> share{};
  std::string held;
  for (int i = 0; i < 6; ++i) {
    const double prior_std = std::sqrt(i < 3 ? prior.accel_var : prior.gyro_var);
    share[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, c.biases.front()(i, i))) / prior_std;
    if (share[static_cast<std::size_t>(i)] >= kHeldByPriorShare) {
      char item[64];
      std::snprintf(item, sizeof(item), "%s%s (%.0f%%)", held.empty() ? "" : ", ", kBiasComponents[i],
                    100.0 * share[static_cast<std::size_t>(i)]);
      held += item;
    }
  }
  r->bias_prior_share = share;
  if (!held.empty()) {
    r->warnings.push_back("held by the bias prior only (their standard deviation, as a share of the prior's): " + held +
                          "; the data do not observe them (at constant attitude the accelerometer bias across gravity "
                          "trades against roll and pitch; an attitude change observes it)");
  }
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
  if (r.covariances) ReportBiasesHeldByPrior(p, *r.covariances, &r);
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
