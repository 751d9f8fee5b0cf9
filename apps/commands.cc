#include "commands.h"

#include <iostream>

namespace obslam::apps {

const std::vector<Command>& Commands() {
  static const std::vector<Command> kCommands = {
      {"observability", "PWCS and time-varying observability analysis of a scenario",
       "obslam observability --scenario FILE [--format text|json]",
       "Builds the paper's PWCS local and total observability matrices (r frozen per\n"
       "segment) and the time-varying TOM along the true trajectory, computes their\n"
       "numerical rank and null space (column-scaled SVD, or with the landmarks\n"
       "eliminated for large problems), names the null space in gauge directions\n"
       "(translation_x/y/z, yaw, roll, pitch, landmark_<id>) and the observable modes,\n"
       "and says where the two analyses disagree. FILE is a scenario YAML file or a\n"
       "built-in name (paper-case-1 ... paper-case-4, paper-section-6).",
       {"scenario", "format", "sign", "transition", "method", "rank_tol"}, &RunObservability},
      {"demo", "the paper's scenarios end to end (observability for now)",
       "obslam demo [--out DIR]",
       "Runs the observability analysis of the paper's Table-1 cases and Section-6\n"
       "scenario, prints a summary table and writes per-scenario reports (text and\n"
       "JSON) and summary.json into DIR (default ./obslam-demo).",
       {"out", "quiet"}, &RunDemo},
  };
  return kCommands;
}

int Fail(const std::string& message) {
  std::cerr << "obslam: " << message << "\n";
  return 1;
}

int UsageError(const std::string& message) {
  std::cerr << "obslam: " << message << "\n(see 'obslam help')\n";
  return 2;
}

}  // namespace obslam::apps
