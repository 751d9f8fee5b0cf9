#include <algorithm>
#include <iostream>

#include <gflags/gflags.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "flags.h"
#include "obslam/evaluation/bench_suite.h"
#include "obslam/evaluation/figures.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/file_io.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/text_table.h"
#include "obslam/diagnostics/gauge_analysis.h"
#include "obslam/diagnostics/gauge_report.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/observability_report.h"
#include "obslam/solver/batch_smoother.h"

namespace obslam::apps {

namespace {

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : " ") + n;
  return out;
}

// The paper's Table-1 cases and Section-6 scenario: reports into dir, their
// summary into `summary`, a table into `table`.
Status Observability(const std::string& dir, nlohmann::ordered_json* summary, std::string* table) {
  if (Status s = EnsureDirectory(dir); !s.ok()) return s;
  TextTable t({"scenario", "PWCS TOM rank", "time-varying rank", "PWCS null space", "time-varying null space"});
  for (const BuiltinScenario& builtin : BuiltinScenarios()) {
    const std::string name = builtin.name;
    if (name.rfind("paper-", 0) != 0) continue;
    StatusOr<Scenario> scenario = LoadScenarioFromString(builtin.yaml, name);
    if (!scenario.ok()) return scenario.status();
    StatusOr<ObservabilityReport> report = AnalyzeObservability(scenario.value(), {});
    if (!report.ok()) return report.status();
    const ObservabilityReport& r = report.value();
    if (Status s = WriteFileAtomically(dir + "/" + name + ".json", ObservabilityJson(r).dump(2) + "\n"); !s.ok()) {
      return s;
    }
    if (Status s = WriteFileAtomically(dir + "/" + name + ".txt", FormatObservabilityText(r)); !s.ok()) return s;
    (*summary)[name] = {{"states", r.states},
                        {"pwcs",
                         {{"rank", r.pwcs.rank.rank},
                          {"nullity", r.pwcs.rank.nullity()},
                          {"null_space", r.pwcs.null_space.gauges}}},
                        {"time_varying",
                         {{"rank", r.time_varying.rank.rank},
                          {"nullity", r.time_varying.rank.nullity()},
                          {"null_space", r.time_varying.null_space.gauges}}},
                        {"disagreements", r.disagreements}};
    t.AddRow({name, std::to_string(r.pwcs.rank.rank) + "/" + std::to_string(r.states),
              std::to_string(r.time_varying.rank.rank) + "/" + std::to_string(r.states),
              Joined(r.pwcs.null_space.gauges), Joined(r.time_varying.null_space.gauges)});
  }
  *table = t.Render();
  return Status::Ok();
}

}  // namespace

int RunDemo() {
  const auto progress = [](const std::string& line) {
    if (!FLAGS_quiet) std::cerr << "demo: " << line << "\n";
  };

  evaluation::BenchSuiteOptions options;
  options.map_size = false;
  // 25 runs keep the demo well under a minute; `obslam bench` defaults to 50.
  const bool runs_given = !gflags::GetCommandLineFlagInfoOrDie("runs").is_default;
  options.monte_carlo_options.runs = runs_given ? FLAGS_runs : 25;
  options.progress = progress;
  if (!FLAGS_quiet) {
    options.monte_carlo_options.progress = [](int done, int total) {
      if (done == total || done % std::max(1, total / 5) == 0) {
        std::cerr << "demo: Monte Carlo " << done << "/" << total << " runs\n";
      }
    };
  }

  StatusOr<OutputFolder> folder = PrepareOutFolder("demo", "obslam-demo", {});
  if (!folder.ok()) return Fail(folder.status().message());
  const std::string out = folder.value().dir();

  nlohmann::ordered_json summary;
  std::string observability_table, gauge_line, figures;
  std::optional<evaluation::BenchSuiteResult> suite;
  const Status written = folder.value().Commit([&](const std::string& dir) -> Status {
    progress("observability of the paper's scenarios (PWCS and time-varying TOM)");
    if (Status s = Observability(dir + "/observability", &summary["observability"], &observability_table); !s.ok()) {
      return s;
    }
    StatusOr<evaluation::BenchSuiteResult> result = evaluation::RunBenchSuite(options);
    if (!result.ok()) return result.status();
    suite = std::move(result).value();
    const Dataset& dataset = *suite->paper_dataset;
    if (Status s = WriteDataset(dir + "/dataset", dataset); !s.ok()) return s;
    if (Status s = evaluation::WriteBenchCsv(dir, *suite); !s.ok()) return s;

    progress("gauge report of the smoother's problem");
    SmootherOptions smoother;
    smoother.progress = false;
    StatusOr<std::unique_ptr<SmootherProblem>> problem = SmootherProblem::Build(dataset, smoother);
    if (!problem.ok()) return problem.status();
    if (!Solve(smoother, problem.value().get()).converged) return Status::Error("the smoother did not converge");
    StatusOr<GaugeReport> gauge = AnalyzeGauges(problem.value().get());
    if (!gauge.ok()) return gauge.status();
    if (Status s = WriteFileAtomically(dir + "/gauge.txt", FormatGaugeText(gauge.value())); !s.ok()) return s;
    const nlohmann::ordered_json gauge_json = GaugeJson(gauge.value());
    if (Status s = WriteFileAtomically(dir + "/gauge.json", gauge_json.dump(2) + "\n"); !s.ok()) return s;
    gauge_line = GaugeSummaryLine(problem.value().get());

    progress("figures");
    if (Status s = evaluation::DrawFigures(dir, out, &figures); !s.ok()) return s;
    const nlohmann::ordered_json suite_summary = suite->Summary();
    for (auto it = suite_summary.begin(); it != suite_summary.end(); ++it) summary[it.key()] = it.value();
    summary["gauge"] = {{"jacobian", gauge_json["jacobian"]},
                        {"tom_match", gauge_json["tom_match"]},
                        {"gauges", gauge_json["gauges"]}};
    return WriteFileAtomically(dir + "/summary.json", summary.dump(2) + "\n");
  });
  if (!written.ok()) return Fail(written.message());

  std::cout << "Observability of the paper's scenarios (reports in " << out << "/observability/)\n"
            << observability_table
            << "The PWCS analysis (r frozen per segment) reports yaw observable once the specific\n"
               "force turns; along the true trajectory yaw is a gauge freedom like the three\n"
               "translations.\n\n"
            << suite->Text() << "\nGauge of the smoother's problem on the simulated flight (" << out
            << "/gauge.txt): " << gauge_line << "\n\nDataset in " << out << "/dataset/, CSV files and summary.json in "
            << out << "/; " << figures << "\n";
  return 0;
}

}  // namespace obslam::apps
