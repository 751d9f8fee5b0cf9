#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <gflags/gflags.h>

#include "commands.h"
#include "flags.h"
#include "obslam/core/message_text.h"
#include "obslam/evaluation/bench_suite.h"
#include "obslam/evaluation/figures.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/file_io.h"
#include "obslam/core/output_folder.h"

namespace obslam::apps {

int RunBench() {
  evaluation::BenchSuiteOptions options;
  options.paper = options.monte_carlo = options.large_prior = options.map_size = false;
  bool real_imu = false;
  std::stringstream parts(FLAGS_parts);
  for (std::string part; std::getline(parts, part, ',');) {
    if (part == "paper") {
      options.paper = true;
    } else if (part == "monte_carlo") {
      options.monte_carlo = true;
    } else if (part == "large_prior") {
      options.large_prior = true;
    } else if (part == "real_imu") {
      real_imu = true;
    } else if (part == "map_size") {
      options.map_size = true;
    } else {
      return UsageError("--parts: unknown part " + QuoteForMessage(part) +
                        " (paper, monte_carlo, large_prior, real_imu, map_size)");
    }
  }
  options.map_size_options.landmarks.clear();
  std::stringstream sizes(FLAGS_map_sizes);
  for (std::string size; std::getline(sizes, size, ',');) {
    std::size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(size, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != size.size() || value < 1 || value > 100000) {
      return UsageError("--map_sizes: " + QuoteForMessage(size) + " is not a number of landmarks in [1, 100000]");
    }
    options.map_size_options.landmarks.push_back(value);
  }
  options.seed = static_cast<std::uint64_t>(FLAGS_seed);
  options.monte_carlo_options.runs = FLAGS_runs;
  std::vector<std::string> inputs;
  if (!FLAGS_scenario.empty()) {
    StatusOr<Scenario> s = LoadScenario(FLAGS_scenario);
    if (!s.ok()) return Fail(s.status().message());
    inputs = ScenarioInputs(FLAGS_scenario, s.value());
    options.monte_carlo_scenario = std::move(s).value();
  }
  if (real_imu) {
    // Asked for by name (or its scenario named), the part must run; as one
    // of the default parts it is skipped, said, where its file is absent.
    const bool required = !gflags::GetCommandLineFlagInfoOrDie("parts").is_default ||
                          !gflags::GetCommandLineFlagInfoOrDie("real_imu_scenario").is_default;
    StatusOr<Scenario> s = LoadScenario(FLAGS_real_imu_scenario);
    if (s.ok()) {
      // The files the scenario's trajectory is read from (a real flight's).
      for (const std::string& f : {s.value().trajectory.pose_file, s.value().trajectory.imu_file}) {
        if (!f.empty() && !std::ifstream(f).good()) s = Status::Error(FLAGS_real_imu_scenario + ": cannot read " + f);
      }
    }
    if (s.ok()) {
      const std::vector<std::string> more = ScenarioInputs(FLAGS_real_imu_scenario, s.value());
      inputs.insert(inputs.end(), more.begin(), more.end());
      options.real_imu_scenario = std::move(s).value();
    } else if (required) {
      return Fail("real_imu: " + s.status().message());
    } else {
      options.real_imu_skipped = s.status().message();
      std::cerr << "bench: real_imu skipped: " << options.real_imu_skipped << "\n";
    }
  }
  StatusOr<OutputFolder> folder = PrepareOutFolder("bench", "obslam-bench", inputs);
  if (!folder.ok()) return Fail(folder.status().message());
  if (!FLAGS_quiet) {
    options.progress = [](const std::string& line) { std::cerr << "bench: " << line << "\n"; };
    options.monte_carlo_options.progress = [](int done, int total) {
      if (done == total || done % std::max(1, total / 10) == 0) {
        std::cerr << "bench: Monte Carlo " << done << "/" << total << " runs\n";
      }
    };
    options.map_size_options.progress = [](const std::string& line) { std::cerr << "bench: " << line << "\n"; };
  }
  StatusOr<evaluation::BenchSuiteResult> result = evaluation::RunBenchSuite(options);
  if (!result.ok()) return Fail(result.status().message());
  const evaluation::BenchSuiteResult& r = result.value();

  const std::string out = folder.value().dir();
  std::string figures;
  const Status written = folder.value().Commit([&](const std::string& dir) {
    if (Status s = evaluation::WriteBenchCsv(dir, r); !s.ok()) return s;
    if (Status s = evaluation::DrawFigures(dir, out, &figures); !s.ok()) return s;
    return WriteFileAtomically(dir + "/summary.json", r.Summary().dump(2) + "\n");
  });
  if (!written.ok()) return Fail(written.message());
  std::cout << r.Text() << "\nCSV files and summary.json in " << out << "/; " << figures << "\n";
  return 0;
}

}  // namespace obslam::apps
