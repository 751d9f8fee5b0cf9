#include <iostream>

#include "commands.h"
#include "flags.h"
#include "smoother_flags.h"
#include "obslam/core/message_text.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/text_table.h"
#include "obslam/core/units.h"
#include "obslam/report/estimator_summary.h"
#include "obslam/report/noise_scales.h"
#include "obslam/report/truth_evaluation.h"
#include "obslam/solver/ekf_run.h"

namespace obslam::apps {

int RunEkf() {
  if (FLAGS_dataset.empty()) return UsageError("ekf needs --dataset DIR");
  if (FLAGS_out.empty()) return UsageError("ekf needs --out DIR");
  EkfOptions options;
  if (!FromString(FLAGS_variant, &options.variant)) {
    return UsageError("--variant must be standard, fej, invariant or truth, got " + QuoteForMessage(FLAGS_variant));
  }
  if (!FromString(FLAGS_landmark_init, &options.landmark_initialization)) {
    return UsageError("--landmark_init must be first_observation or augmented_prior, got " + QuoteForMessage(FLAGS_landmark_init));
  }
  if (!FromString(FLAGS_sign, &options.sign)) {
    return UsageError("--sign must be consistent or paper, got " + QuoteForMessage(FLAGS_sign));
  }
  if (std::string error; !BiasModeFromFlags(&options.biases, &error)) return UsageError(error);
  if (!FromString(FLAGS_update, &options.update)) {
    return UsageError("--update must be iterated, stacked or sequential, got " + QuoteForMessage(FLAGS_update));
  }
  if (!FromString(FLAGS_alignment, &options.alignment)) {
    return UsageError("--alignment must be auto, on or off, got " + QuoteForMessage(FLAGS_alignment));
  }
  options.nis_gate_probability = FLAGS_nis_gate;
  options.frozen_geometry_s = FLAGS_frozen_geometry_s;
  options.landmark_window_s = FLAGS_landmark_window_s;
  options.max_depth_sigma_ratio = FLAGS_track_depth_sigma;
  StatusOr<OutputFolder> out = PrepareOutFolder("ekf", "", {FLAGS_dataset});
  if (!out.ok()) return Fail(out.status().message());

  StatusOr<Dataset> dataset = ReadDatasetOfFlags("ekf");
  if (!dataset.ok()) return Fail(dataset.status().message());
  NoiseScales scales;
  if (!FLAGS_noise_from.empty()) {
    StatusOr<NoiseScales> read = ReadNoiseScales(FLAGS_noise_from + "/summary.json");
    if (!read.ok()) return Fail("--noise_from: " + read.status().message());
    scales = std::move(read).value();
    std::string applied;
    for (const auto& [group, scale] : scales) {
      ScaleNoise(group, scale, &dataset.value());
      applied += (applied.empty() ? "" : ", ") + ToString(group) + " x" + FormatG(scale, 4);
    }
    if (!FLAGS_quiet) std::cerr << "ekf: noise from " << FLAGS_noise_from << "/summary.json: sigmas " << applied << "\n";
  }
  StatusOr<EkfResult> result = RunEkf(dataset.value(), options);
  if (!result.ok()) return Fail(result.status().message());
  const EkfResult& r = result.value();
  const TruthEvaluation truth = EvaluateAgainstTruth(dataset.value(), r);
  nlohmann::ordered_json summary = EkfSummaryJson(r, truth);
  if (!FLAGS_noise_from.empty()) {
    summary["noise_from"]["summary"] = FLAGS_noise_from + "/summary.json";
    for (const auto& [group, scale] : scales) summary["noise_from"]["sigma_scale"][ToString(group)] = scale;
  }
  for (const auto& w : summary["warnings"]) std::cerr << "ekf: warning: " << w.get<std::string>() << "\n";
  if (Status s = WriteEstimateFolder(&out.value(), r.estimate, summary.dump(2) + "\n"); !s.ok()) {
    return Fail(s.message());
  }

  TextTable table({"", ""});
  table.AddRow({"estimator", r.EstimatorName() + " (landmarks: " + ToString(options.landmark_initialization) + ")"});
  table.AddRow({"biases", ToString(r.options.biases.value_or(BiasMode::kNone))});
  if (!r.estimate.biases.empty()) {
    const ImuBiases& b = r.estimate.biases.back();
    const Eigen::Matrix<double, 6, 1> s = r.estimate.bias_covariances.back().diagonal().cwiseSqrt();
    table.AddRow({"final accel bias [m/s^2]", FormatVector(b.accel, 4) + " +- " + FormatVector(s.head<3>(), 4)});
    table.AddRow({"final gyro bias [deg/s]",
                  FormatVector(b.gyro * kRadToDeg, 4) + " +- " + FormatVector(s.tail<3>() * kRadToDeg, 4)});
  }
  if (r.alignment) {
    table.AddRow({"aligned start", "tilt sigma " + FormatG(r.alignment->tilt_sigma_deg, 3) + " deg from the " +
                                       std::to_string(r.alignment->observations) + " observations of the first " +
                                       FormatG(r.alignment->window_s, 3) + " s" +
                                       (r.alignment->mismatched_tracks > 0
                                            ? ", " + std::to_string(r.alignment->mismatched_tracks) +
                                                  " mismatched tracks left out"
                                            : std::string()) +
                                       (r.alignment->left_out > 0
                                            ? ", " + std::to_string(r.alignment->left_out) +
                                                  " pixels in neither the start nor an update"
                                            : std::string())});
  }
  table.AddRow({"epochs, landmarks", std::to_string(r.estimate.t_ns.size()) + ", " +
                                         std::to_string(r.estimate.landmarks.size())});
  table.AddRow({"observations", std::to_string(r.observations) + " (" + std::to_string(r.updates) + " updates, " +
                                    std::to_string(r.initialized) + " initialising, " +
                                    (r.measurement_dim == 2 ? std::to_string(r.waiting) + " waiting, " : "") +
                                    std::to_string(r.rejected) + " rejected by the gate)"});
  if (r.measurement_dim == 2) {
    table.AddRow({"tracks never triangulated", std::to_string(r.untriangulated_tracks) + " (" +
                                                   std::to_string(r.untriangulated_pixels) + " pixels)"});
  }
  if (r.updates > 0 && options.variant != EkfVariant::kTruth) {
    table.AddRow({"mean NIS", FormatF(r.nis_sum / r.updates, 3) + " (" + std::to_string(r.measurement_dim) +
                                  " when consistent)"});
  }
  table.AddRow({"lost", r.lost ? "at " + FormatF(r.lost->at_s, 2) + " s" : "no"});
  table.AddRow({"wall time [s]", FormatF(r.wall_time_s, 3) + " (propagation " + FormatF(r.propagation_s, 3) +
                                     ", update " + FormatF(r.update_s, 3) + ")"});
  AddRmseRows(truth, &table);
  std::cout << "EKF " << FLAGS_dataset << " -> " << FLAGS_out << "\n" << table.Render();
  return r.lost ? kExitFilterLost : 0;
}

}  // namespace obslam::apps
