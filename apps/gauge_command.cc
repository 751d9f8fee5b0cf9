#include <iostream>

#include "commands.h"
#include "flags.h"
#include "obslam/core/message_text.h"
#include "obslam/core/dataset_io.h"
#include "obslam/diagnostics/dataset_gauges.h"
#include "obslam/diagnostics/gauge_report.h"
#include "smoother_flags.h"

namespace obslam::apps {

int RunGauge() {
  if (FLAGS_dataset.empty()) return UsageError("gauge needs --dataset DIR");
  if (FLAGS_format != "text" && FLAGS_format != "json") {
    return UsageError("--format must be text or json, got " + QuoteForMessage(FLAGS_format));
  }
  Linearization at = Linearization::kSolution;
  if (!FromString(FLAGS_at, &at)) {
    return UsageError("--at must be solution or initial, got " + QuoteForMessage(FLAGS_at));
  }
  GaugeOptions options;
  if (FLAGS_null_space == "dense") {
    options.null_space.method = NullSpaceMethod::kDense;
  } else if (FLAGS_null_space == "sparse") {
    options.null_space.method = NullSpaceMethod::kSparse;
  } else if (FLAGS_null_space != "auto") {
    return UsageError("--null_space must be auto, dense or sparse, got " + QuoteForMessage(FLAGS_null_space));
  }
  options.null_space.relative_tolerance = FLAGS_rank_tol;
  options.pwcs_segment_s = FLAGS_pwcs_segment_s;
  SmootherOptions smoother;
  std::string error;
  if (!SmootherOptionsFromFlags(&smoother, &error)) return UsageError(error);

  StatusOr<Dataset> dataset = ReadDatasetOfFlags("gauge");
  if (!dataset.ok()) return Fail(dataset.status().message());
  StatusOr<GaugeReport> report = AnalyzeDatasetGauges(dataset.value(), smoother, options, at);
  if (!report.ok()) return Fail(report.status().message());
  for (const std::string& w : report.value().warnings) std::cerr << "gauge: warning: " << w << "\n";
  if (FLAGS_format == "json") {
    nlohmann::ordered_json j = GaugeJson(report.value());
    j["dataset"] = FLAGS_dataset;
    j["linearization"] = FLAGS_at;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "Dataset " << FLAGS_dataset << ", linearised at the " << FLAGS_at << "\n"
              << FormatGaugeText(report.value());
  }
  return 0;
}

}  // namespace obslam::apps
