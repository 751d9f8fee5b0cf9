#include <cmath>
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "obslam/evaluation/figures.h"
#include "obslam/core/message_text.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/file_io.h"
#include "obslam/core/output_folder.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/observability_over_time.h"
#include "obslam/diagnostics/observability_report.h"
#include "obslam/diagnostics/observed_flight.h"
#include "smoother_flags.h"

namespace obslam::apps {

namespace {

// DIR/observability_over_time.csv, its notes and figure.
int WriteOverTime(const ObservedFlight& flight, OverTimeOptions o, OutputFolder* folder) {
  const ObservabilityOverTime over_time = ComputeObservabilityOverTime(flight, o);
  std::string figures;
  const Status written = folder->Commit([&](const std::string& dir) {
    std::string notes;
    for (const std::string& n : over_time.notes) notes += n + "\n";
    if (Status s = WriteFileAtomically(dir + "/observability_over_time.csv", OverTimeCsv(over_time)); !s.ok()) return s;
    if (Status s = WriteFileAtomically(dir + "/observability_over_time.txt", notes); !s.ok()) return s;
    return evaluation::DrawFigures(dir, FLAGS_over_time, &figures);
  });
  if (!written.ok()) return Fail(written.message());
  std::cout << "\nObservability over time (" << FLAGS_over_time << "/observability_over_time.csv; " << figures
            << ")\n";
  for (const std::string& n : over_time.notes) std::cout << "  " << n << "\n";
  return 0;
}

}  // namespace

int RunObservability() {
  if (FLAGS_scenario.empty() == FLAGS_dataset.empty()) {
    return UsageError("observability needs --scenario FILE or --dataset DIR (one of them)");
  }
  if (FLAGS_format != "text" && FLAGS_format != "json") {
    return UsageError("--format must be text or json, got " + QuoteForMessage(FLAGS_format));
  }
  ObservabilityOptions options;
  if (!FromString(FLAGS_sign, &options.sign)) {
    return UsageError("--sign must be consistent or paper, got " + QuoteForMessage(FLAGS_sign));
  }
  if (!FromString(FLAGS_transition, &options.transition)) {
    return UsageError("--transition must be exact or first_order, got " + QuoteForMessage(FLAGS_transition));
  }
  if (!FromString(FLAGS_method, &options.method)) {
    return UsageError("--method must be auto, dense or eliminated, got " + QuoteForMessage(FLAGS_method));
  }
  options.rank.relative_tolerance = FLAGS_rank_tol;
  std::optional<BiasMode> biases;
  if (std::string error; !BiasModeFromFlags(&biases, &error)) return UsageError(error);
  options.biases = biases == BiasMode::kConstant || biases == BiasMode::kRandomWalk;
  if (options.biases && options.sign == AttitudeSign::kPaper) {
    return UsageError("--biases " + FLAGS_biases + " has the consistent attitude sign only (not --sign paper)");
  }

  // The --over_time folder, checked before the work.
  std::optional<OutputFolder> over_time_folder;
  if (!FLAGS_over_time.empty()) {
    StatusOr<OutputFolder> folder = PrepareFolder("observability", FLAGS_over_time,
                                                  {FLAGS_scenario.empty() ? FLAGS_dataset : FLAGS_scenario});
    if (!folder.ok()) return Fail(folder.status().message());
    over_time_folder = std::move(folder).value();
  }

  StatusOr<ObservabilityReport> report = Status::Error("no flight");
  StatusOr<ObservedFlight> flight = Status::Error("no flight");
  OverTimeOptions over_time;
  if (!FLAGS_scenario.empty()) {
    StatusOr<Scenario> scenario = LoadScenario(FLAGS_scenario);
    if (!scenario.ok()) return Fail(scenario.status().message());
    report = AnalyzeObservability(scenario.value(), options);
    if (!FLAGS_over_time.empty()) flight = ObservedFlightOfScenario(scenario.value());
    over_time = OverTimeOptionsOf(scenario.value().camera, scenario.value().prior, scenario.value().landmark_prior_var,
                                  options.biases, scenario.value().bias_prior);
  } else {
    DatasetFlightOptions flight_options;
    std::string error;
    if (!SmootherOptionsFromFlags(&flight_options.smoother, &error)) return UsageError(error);
    flight_options.smoother.progress = false;
    flight_options.segment_s = FLAGS_pwcs_segment_s;
    StatusOr<Dataset> dataset = ReadDatasetOfFlags("observability");
    if (!dataset.ok()) return Fail(dataset.status().message());
    flight = ObservedFlightOfDataset(dataset.value(), FLAGS_dataset, flight_options);
    if (!flight.ok()) return Fail(flight.status().message());
    report = AnalyzeObservability(flight.value(), options);
    const DatasetConfig& config = dataset.value().config;
    over_time = OverTimeOptionsOf(config.camera, config.prior, config.landmark_prior_var, options.biases, config.bias_prior);
  }
  if (!report.ok()) return Fail(report.status().message());
  if (FLAGS_format == "json") {
    std::cout << ObservabilityJson(report.value()).dump(2) << "\n";
  } else {
    std::cout << FormatObservabilityText(report.value());
  }
  if (FLAGS_over_time.empty()) return 0;
  if (!flight.ok()) return Fail(flight.status().message());
  over_time.sign = options.sign;
  return WriteOverTime(flight.value(), over_time, &*over_time_folder);
}

}  // namespace obslam::apps
