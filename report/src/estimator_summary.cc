#include "obslam/report/estimator_summary.h"

#include <cmath>
#include <string>
#include <vector>

#include "obslam/core/resident_memory.h"

namespace obslam {

namespace {

// The estimator's warnings, then the evaluation's note (the RMSE over part of
// the flight, or none).
std::vector<std::string> Warnings(std::vector<std::string> warnings, const TruthEvaluation& truth) {
  if (!truth.note.empty()) warnings.push_back(truth.note);
  return warnings;
}

nlohmann::ordered_json RmseJson(const TruthEvaluation& truth) {
  nlohmann::ordered_json j = {{"samples", truth.rmse->samples},
                              {"position_m", truth.rmse->position_m},
                              {"velocity_mps", truth.rmse->velocity_mps},
                              {"attitude_deg", truth.rmse->attitude_deg}};
  if (truth.landmark_rmse_m) j["landmark_m"] = *truth.landmark_rmse_m;
  return j;
}

// {"imu": {"residuals", "chi_square", "redundancy", "variance_factor"}, ...,
// "sigma_scale": {"imu": 3.1, "camera": 1.0}, "rounds": 2}.
nlohmann::ordered_json NoiseJson(const NoiseConsistency& fit, const std::vector<std::pair<NoiseGroup, double>>& scales,
                                 int rounds) {
  nlohmann::ordered_json j;
  for (const NoiseGroupFit& g : fit.groups) {
    const double factor = g.VarianceFactor();
    j[ToString(g.group)] = {{"residuals", g.residuals},
                            {"chi_square", g.chi_square},
                            {"redundancy", g.redundancy},
                            {"variance_factor", std::isfinite(factor) ? nlohmann::ordered_json(factor) : nullptr}};
  }
  for (const auto& [group, scale] : scales) j["sigma_scale"][ToString(group)] = scale;
  if (!scales.empty()) j["rounds"] = rounds;
  return j;
}

}  // namespace

nlohmann::ordered_json RefineSummaryJson(const RefineResult& r, const TruthEvaluation& truth) {
  const SmootherProblem& p = *r.problem;
  nlohmann::ordered_json j;
  j["estimator"] = "batch";
  j["wall_time_s"] = r.wall_time_s;
  j["converged"] = r.solve.converged;
  j["termination"] = r.solve.termination;
  j["iterations"] = r.solve.iterations;
  j["initialization"] = ToString(r.solve.initialization);
  if (!r.solve.initialization_note.empty()) j["initialization_note"] = r.solve.initialization_note;
  j["initialization_iterations"] = r.solve.initialization_iterations;
  j["initial_cost"] = r.solve.initial_cost;
  j["final_cost"] = r.solve.final_cost;
  j["keyframes"] = p.num_keyframes();
  j["keyframe_interval_s"] = p.options().keyframe_interval_s;
  j["frames_between_keyframes"] = p.frames().size();
  if (r.frame_pose_noise.observations > 0) {
    j["frame_pose_noise"] = {{"observations", r.frame_pose_noise.observations},
                             {"median_share", r.frame_pose_noise.median_share},
                             {"largest_share", r.frame_pose_noise.largest_share}};
  }
  j["landmarks"] = p.num_landmarks();
  j["observations"] = p.num_observations();
  j["dropped_observations"] = p.dropped_observations();
  if (!r.rejected_track_ids.empty()) j["rejected_tracks"] = r.rejected_track_ids;
  j["parameters"] = r.solve.parameters;
  j["residuals"] = r.solve.residuals;
  j["gauge"] = ToString(p.gauge());
  j["biases"] = ToString(p.bias_mode());
  j["linear_solver"] = r.solve.linear_solver;
  j["threads"] = r.threads;
  j["covariance_gauge"] = r.covariances ? nlohmann::ordered_json(r.covariances->gauge) : nlohmann::ordered_json(nullptr);
  if (r.covariances && r.covariances->shift > 0.0) {
    j["covariance_shift"] = r.covariances->shift;
    j["covariance_note"] = r.covariances->note;
  }
  if (!r.covariance_error.empty()) j["covariance_error"] = r.covariance_error;
  j["noise_model"] = ToString(r.noise_model);
  if (r.noise) j["noise"] = NoiseJson(*r.noise, r.noise_scales, r.noise_rounds);
  if (!r.noise_error.empty()) j["noise_error"] = r.noise_error;
  if (r.bias_prior_share) {
    for (std::size_t i = 0; i < 6; ++i) j["bias_prior_share"][kBiasComponentNames[i]] = (*r.bias_prior_share)[i];
  }
  j["times_s"] = {{"build", r.build_s},
                  {"initialization", r.solve.initialization_s},
                  {"solve", r.solve.total_s - r.solve.initialization_s},
                  {"evaluation", r.solve.evaluation_s},
                  {"linear_solver", r.solve.linear_solver_s},
                  {"covariance", r.covariances ? r.covariances->seconds : 0.0},
                  {"noise_fit", r.noise ? r.noise->seconds : 0.0}};
  if (!r.peak_memory_mb.empty()) {
    j["peak_memory_mb"]["whole"] = PhaseMemory::Peak(r.peak_memory_mb);
    for (const auto& [phase, mb] : r.peak_memory_mb) j["peak_memory_mb"]["phases"][phase] = mb;
  }
  if (!truth.note.empty()) j["rmse_note"] = truth.note;
  j["warnings"] = Warnings(r.warnings, truth);
  if (truth.rmse) {
    j["rmse"] = RmseJson(truth);
    j["rmse"]["aligned_4dof"] = truth.rmse->alignment.has_value();
  }
  return j;
}

nlohmann::ordered_json EkfSummaryJson(const EkfResult& r, const TruthEvaluation& truth) {
  nlohmann::ordered_json j;
  j["estimator"] = r.EstimatorName();
  j["wall_time_s"] = r.wall_time_s;
  j["variant"] = ToString(r.options.variant);
  j["landmark_initialization"] = ToString(r.options.landmark_initialization);
  j["biases"] = ToString(r.options.biases.value_or(BiasMode::kNone));
  j["epochs"] = r.estimate.t_ns.size();
  j["landmarks"] = r.estimate.landmarks.size();
  j["observations"] = r.observations;
  j["updates"] = r.updates;
  j["rejected"] = r.rejected;
  j["dropped_observations"] = r.dropped;
  j["skipped_observations"] = r.skipped;
  j["initialized"] = r.initialized;
  if (r.measurement_dim == 2) {
    j["pixel_tracks"] = {{"waiting_pixels", r.waiting},
                         {"untriangulated_tracks", r.untriangulated_tracks},
                         {"untriangulated_pixels", r.untriangulated_pixels},
                         {"tracks_tested", r.tracks_tested},
                         {"tracks_rejected", r.tracks_rejected}};
  }
  j["nis_dof"] = r.measurement_dim;
  const int nis_count = r.options.variant == EkfVariant::kTruth ? 0 : r.updates;
  j["mean_nis"] = nis_count > 0 ? nlohmann::ordered_json(r.nis_sum / nis_count) : nlohmann::ordered_json(nullptr);
  j["nis_gate"] = std::isfinite(r.gate) ? nlohmann::ordered_json(r.gate) : nlohmann::ordered_json(nullptr);
  j["update"] = ToString(r.options.update);
  j["alignment"] = r.alignment ? nlohmann::ordered_json{{"window_s", r.alignment->window_s},
                                                      {"observations", r.alignment->observations},
                                                      {"tilt_sigma_deg", r.alignment->tilt_sigma_deg},
                                                      {"mismatched_tracks", r.alignment->mismatched_tracks},
                                                      {"untriangulated_tracks", r.alignment->untriangulated_tracks},
                                                      {"left_out_pixels", r.alignment->left_out}}
                             : nlohmann::ordered_json(nullptr);
  j["lost"] = r.lost ? nlohmann::ordered_json{{"at_s", r.lost->at_s}, {"why", r.lost->why}} : nlohmann::ordered_json(nullptr);
  j["times_s"] = {{"propagation", r.propagation_s}, {"update", r.update_s}};
  if (!truth.note.empty()) j["rmse_note"] = truth.note;
  j["warnings"] = Warnings(r.warnings, truth);
  if (!r.estimate.biases.empty()) {
    const ImuBiases& b = r.estimate.biases.back();
    const Eigen::Matrix<double, 6, 1> sigma = r.estimate.bias_covariances.back().diagonal().cwiseSqrt();
    const auto array = [](const Eigen::Vector3d& v) { return nlohmann::ordered_json::array({v.x(), v.y(), v.z()}); };
    nlohmann::ordered_json f = {{"accel", array(b.accel)},
                                {"gyro", array(b.gyro)},
                                {"accel_sigma", array(sigma.head<3>())},
                                {"gyro_sigma", array(sigma.tail<3>())}};
    if (truth.true_final_biases) {
      f["true_accel"] = array(truth.true_final_biases->accel);
      f["true_gyro"] = array(truth.true_final_biases->gyro);
      Eigen::Matrix<double, 6, 1> e;
      e << b.accel - truth.true_final_biases->accel, b.gyro - truth.true_final_biases->gyro;
      const Eigen::Matrix<double, 6, 1> z = e.cwiseQuotient(sigma);
      f["error_sigmas"] = std::vector<double>(z.data(), z.data() + 6);
    }
    j["final_biases"] = f;
  }
  if (truth.rmse) j["rmse"] = RmseJson(truth);
  return j;
}

}  // namespace obslam
