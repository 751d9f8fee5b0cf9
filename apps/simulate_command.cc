#include <cstdio>
#include <iostream>

#include "commands.h"
#include "flags.h"
#include "obslam/core/builtin_scenarios.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/file_io.h"
#include "obslam/core/simulation.h"

namespace obslam::apps {

int RunSimulate() {
  if (FLAGS_scenario.empty()) return UsageError("simulate needs --scenario FILE");
  if (FLAGS_out.empty()) return UsageError("simulate needs --out DIR");
  StatusOr<Scenario> scenario = LoadScenario(FLAGS_scenario);
  if (!scenario.ok()) return Fail(scenario.status().message());
  StatusOr<OutputFolder> out = PrepareOutFolder(kDatasetCommand, "", ScenarioInputs(FLAGS_scenario, scenario.value()));
  if (!out.ok()) return Fail(out.status().message());

  SimulationOptions options;
  options.seed = static_cast<std::uint64_t>(FLAGS_seed);
  options.exact_initial = FLAGS_exact_initial;
  if (!FLAGS_quiet) options.progress = [](const std::string& stage) { std::cerr << "simulate: " << stage << "\n"; };
  options.check_size = [&out](const DatasetSizeEstimate& estimate) {
    std::vector<std::string> warnings;
    const Status s = CheckDatasetSize(estimate, AvailableBytes(out.value().dir()), &warnings);
    for (const std::string& w : warnings) std::cerr << "simulate: warning: " << w << "\n";
    return s;
  };
  StatusOr<SimulatedDataset> simulated = SimulateDataset(scenario.value(), options);
  if (!simulated.ok()) return Fail(simulated.status().message());
  const Dataset& d = simulated.value().dataset;
  if (!FLAGS_quiet) std::cerr << "simulate: writing " << FLAGS_out << "\n";
  if (Status s = WriteDataset(&out.value(), d); !s.ok()) return Fail(s.message());

  const double duration = ToSeconds(d.imu.back().t_ns - d.imu.front().t_ns);
  if (d.config.camera.model == CameraModel::kPinhole) {
    const std::size_t cameras = d.config.camera.pinhole_cameras.size();
    std::printf("wrote %s: %zu IMU samples (%.1f s), %zu pixel observations of %d tracks (pinhole, %s), "
                "%zu outlier tracks, ground truth\n",
                FLAGS_out.c_str(), d.imu.size(), duration, d.pixel_observations.size(), simulated.value().num_tracks,
                cameras == 1 ? "monocular" : "stereo", simulated.value().outlier_track_ids.size());
    return 0;
  }
  std::printf("wrote %s: %zu IMU samples (%.1f s), %zu observations of %zu landmarks (%s), ground truth\n",
              FLAGS_out.c_str(), d.imu.size(), duration, d.observations.size(),
              d.landmarks ? d.landmarks->size() : 0u, ToString(d.config.camera.model).c_str());
  return 0;
}

}  // namespace obslam::apps
