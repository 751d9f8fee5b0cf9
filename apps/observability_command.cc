#include <iostream>

#include "commands.h"
#include "flags.h"
#include "obslam/core/message_text.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/observability_report.h"

namespace obslam::apps {

int RunObservability() {
  if (FLAGS_scenario.empty()) return UsageError("observability needs --scenario FILE");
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

  StatusOr<Scenario> scenario = LoadScenario(FLAGS_scenario);
  if (!scenario.ok()) return Fail(scenario.status().message());
  StatusOr<ObservabilityReport> report = AnalyzeObservability(scenario.value(), options);
  if (!report.ok()) return Fail(report.status().message());
  if (FLAGS_format == "json") {
    std::cout << ObservabilityJson(report.value()).dump(2) << "\n";
  } else {
    std::cout << FormatObservabilityText(report.value());
  }
  return 0;
}

}  // namespace obslam::apps
