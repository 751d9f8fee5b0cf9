#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "flags.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/file_io.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/text_table.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/diagnostics/observability_report.h"

namespace obslam::apps {

int RunDemo() {
  const std::string out = FLAGS_out.empty() ? "obslam-demo" : FLAGS_out;
  const std::string dir = out + "/observability";
  if (Status s = EnsureDirectory(dir); !s.ok()) return Fail(s.message());

  nlohmann::ordered_json summary;
  TextTable table({"scenario", "PWCS TOM rank", "time-varying rank", "PWCS null space",
                   "time-varying null space"});
  for (const BuiltinScenario& builtin : BuiltinScenarios()) {
    const std::string name = builtin.name;
    if (name.rfind("paper-", 0) != 0) continue;
    if (!FLAGS_quiet) std::cerr << "observability: " << name << "\n";
    StatusOr<Scenario> scenario = LoadScenarioFromString(builtin.yaml, name);
    if (!scenario.ok()) return Fail(scenario.status().message());
    StatusOr<ObservabilityReport> report = AnalyzeObservability(scenario.value(), {});
    if (!report.ok()) return Fail(report.status().message());
    const ObservabilityReport& r = report.value();
    const nlohmann::ordered_json j = ObservabilityJson(r);
    if (Status s = WriteFileAtomically(dir + "/" + name + ".json", j.dump(2) + "\n"); !s.ok()) {
      return Fail(s.message());
    }
    if (Status s = WriteFileAtomically(dir + "/" + name + ".txt", FormatObservabilityText(r));
        !s.ok()) {
      return Fail(s.message());
    }
    summary["observability"][name] = {
        {"states", r.states},
        {"pwcs", {{"rank", r.pwcs.rank.rank}, {"nullity", r.pwcs.rank.nullity()},
                  {"null_space", r.pwcs.null_space.gauges}}},
        {"time_varying", {{"rank", r.time_varying.rank.rank},
                          {"nullity", r.time_varying.rank.nullity()},
                          {"null_space", r.time_varying.null_space.gauges}}},
        {"disagreements", r.disagreements}};
    std::string pwcs_null;
    for (const std::string& g : r.pwcs.null_space.gauges) pwcs_null += (pwcs_null.empty() ? "" : " ") + g;
    std::string tv_null;
    for (const std::string& g : r.time_varying.null_space.gauges) tv_null += (tv_null.empty() ? "" : " ") + g;
    table.AddRow({name, std::to_string(r.pwcs.rank.rank) + "/" + std::to_string(r.states),
                  std::to_string(r.time_varying.rank.rank) + "/" + std::to_string(r.states),
                  pwcs_null, tv_null});
  }
  if (Status s = WriteFileAtomically(out + "/summary.json", summary.dump(2) + "\n"); !s.ok()) {
    return Fail(s.message());
  }
  std::cout << "Observability of the paper's scenarios (details in " << dir << "/)\n"
            << table.Render()
            << "The PWCS analysis (r frozen per segment) reports yaw observable once the specific\n"
               "force turns; along the true trajectory yaw is a gauge freedom like the three\n"
               "translations. Summary: "
            << out << "/summary.json\n";
  return 0;
}

}  // namespace obslam::apps
