// The EKF's update and gate policies (ekf_options.h's EkfUpdate) against each
// other, by Monte Carlo: every run simulates the scenario with its own seed
// (the initial estimate drawn from its prior) and runs each variant with
//   sequential          one observation at a time, each gated on its NIS
//   sequential, no gate the same with --nis_gate=0
//   stacked             the epoch at once, one linearisation, gated after
//   iterated            the epoch at once, relinearised
//   iterated, aligned   the same from an aligned start (ekf_options.h's
//                       StartAlignment; the default for priors over 5 deg)
// (the others with the start not aligned)
// and reports per policy the runs lost (filter_divergence.h), the RMS over
// runs of the position and attitude RMSE, the worst run's position RMSE, the
// share of observations rejected, and the median wall time per run.
//
//   build/benchmarks/ekf_gating [--runs=50] [--scenario=large-attitude-error]
//   build/benchmarks/ekf_gating --scenario=paper-section-6 --runs=20

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gflags/gflags.h>

#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/simulation.h"
#include "obslam/core/text_table.h"
#include "obslam/report/truth_evaluation.h"
#include "obslam/solver/ekf_run.h"

DEFINE_int32(runs, 50, "Monte-Carlo runs (seeds 1..runs)");
DEFINE_string(scenario, "large-attitude-error", "a built-in scenario name or a scenario file");
DEFINE_int32(threads, 2, "runs in parallel");

namespace obslam::evaluation {
namespace {

struct Policy {
  const char* name;
  EkfUpdate update;
  double gate;
  StartAlignment alignment;
};
constexpr Policy kPolicies[] = {{"sequential", EkfUpdate::kSequential, 0.9999, StartAlignment::kOff},
                                {"sequential, no gate", EkfUpdate::kSequential, 0.0, StartAlignment::kOff},
                                {"stacked", EkfUpdate::kStacked, 0.9999, StartAlignment::kOff},
                                {"iterated", EkfUpdate::kIterated, 0.9999, StartAlignment::kOff},
                                {"iterated, aligned", EkfUpdate::kIterated, 0.9999, StartAlignment::kOn}};
constexpr EkfVariant kVariants[] = {EkfVariant::kStandard, EkfVariant::kFej, EkfVariant::kInvariant};
constexpr int kConfigs = static_cast<int>(std::size(kVariants) * std::size(kPolicies));

struct Outcome {
  bool ok = false, lost = false;
  double position_m = 0.0, attitude_deg = 0.0, rejected_share = 0.0, wall_s = 0.0;
};

int Main() {
  StatusOr<Scenario> scenario = LoadScenario(FLAGS_scenario);
  if (!scenario.ok()) scenario = LoadScenarioFile(FLAGS_scenario);
  if (!scenario.ok()) {
    std::fprintf(stderr, "ekf_gating: %s\n", scenario.status().message().c_str());
    return 1;
  }
  const int runs = std::max(1, FLAGS_runs);
  std::vector<Outcome> outcomes(static_cast<std::size_t>(runs * kConfigs));
  std::atomic<int> next{0};
  std::mutex error_mutex;
  std::string error;
  const auto worker = [&] {
    for (int run = next++; run < runs; run = next++) {
      SimulationOptions o;
      o.seed = static_cast<std::uint64_t>(run + 1);
      StatusOr<SimulatedDataset> sim = SimulateDataset(scenario.value(), o);
      if (!sim.ok()) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        error = sim.status().message();
        continue;
      }
      int c = 0;
      for (EkfVariant v : kVariants) {
        for (const Policy& p : kPolicies) {
          EkfOptions options;
          options.variant = v;
          options.update = p.update;
          options.nis_gate_probability = p.gate;
          options.alignment = p.alignment;
          StatusOr<EkfResult> r = RunEkf(sim.value().dataset, options);
          Outcome& out = outcomes[static_cast<std::size_t>(run * kConfigs + c++)];
          if (!r.ok()) continue;
          const TruthEvaluation truth = EvaluateAgainstTruth(sim.value().dataset, r.value());
          if (!truth.rmse) continue;
          out.ok = true;
          out.lost = r.value().lost.has_value();
          out.position_m = truth.rmse->position_m;
          out.attitude_deg = truth.rmse->attitude_deg;
          out.rejected_share = static_cast<double>(r.value().rejected) / std::max(1, r.value().observations);
          out.wall_s = r.value().wall_time_s;
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, FLAGS_threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (!error.empty()) {
    std::fprintf(stderr, "ekf_gating: simulation: %s\n", error.c_str());
    return 1;
  }

  TextTable table({"variant", "update", "lost", "RMS pos RMSE [m]", "worst [m]", "RMS att RMSE [deg]", "rejected",
                   "time [s]"});
  int c = 0;
  for (EkfVariant v : kVariants) {
    for (const Policy& p : kPolicies) {
      int lost = 0, ok = 0;
      double p2 = 0.0, a2 = 0.0, worst = 0.0, rejected = 0.0;
      std::vector<double> wall;
      for (int run = 0; run < runs; ++run) {
        const Outcome& o = outcomes[static_cast<std::size_t>(run * kConfigs + c)];
        if (!o.ok) continue;
        ++ok;
        lost += o.lost ? 1 : 0;
        p2 += o.position_m * o.position_m;
        a2 += o.attitude_deg * o.attitude_deg;
        worst = std::max(worst, o.position_m);
        rejected += o.rejected_share;
        wall.push_back(o.wall_s);
      }
      ++c;
      if (ok == 0) {
        table.AddRow({ToString(v), p.name, "failed", "", "", "", "", ""});
        continue;
      }
      std::sort(wall.begin(), wall.end());
      table.AddRow({ToString(v), p.name, std::to_string(lost) + "/" + std::to_string(ok), FormatG(std::sqrt(p2 / ok), 3),
                    FormatG(worst, 3), FormatG(std::sqrt(a2 / ok), 3), FormatF(100.0 * rejected / ok, 1) + "%",
                    FormatF(wall[wall.size() / 2], 3)});
    }
  }
  std::printf("EKF update and gate, %s, %d runs (seeds 1..%d)\n%s", scenario.value().name.c_str(), runs, runs,
              table.Render().c_str());
  std::printf("lost: filter_divergence.h (more than half of 10 s of observations rejected, or their NIS far outside\n"
              "its bounds). RMS over runs of each run's RMSE over its epochs; rejected: mean share per run.\n");
  return 0;
}

}  // namespace
}  // namespace obslam::evaluation

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  return obslam::evaluation::Main();
}
