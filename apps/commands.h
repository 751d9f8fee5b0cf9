#ifndef OBSLAM_APPS_COMMANDS_H_
#define OBSLAM_APPS_COMMANDS_H_

// The obslam subcommands. Each is thin: it reads its flags, calls one library
// entry point, prints the result and returns the process exit code
// (0 success, 1 failure with a message on stderr, 2 usage error).

#include <optional>
#include <string>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/output_folder.h"
#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/core/text_table.h"
#include "obslam/core/trajectory_evaluation.h"

namespace obslam::apps {

struct Command {
  const char* name;
  const char* summary;      // one line for `obslam help`
  const char* usage;        // synopsis
  const char* description;  // what it does and writes
  std::vector<const char*> flags;  // the flags it accepts
  int (*run)();
};

const std::vector<Command>& Commands();

int RunObservability();
int RunDemo();
int RunSimulate();
int RunRefine();
int RunGauge();
int RunEkf();
int RunBench();

// Shared helpers for commands.
// `obslam ekf`: the filter was lost (its outputs are written all the same).
inline constexpr int kExitFilterLost = 3;
int Fail(const std::string& message);       // prints "obslam: message", returns 1
int UsageError(const std::string& message);  // prints it and a hint, returns 2
// The dataset folder of --dataset, read for estimation (positive noise
// values, at least one observation), its readers' warnings printed on stderr
// as "<command>: warning: ..." (--quiet silences progress, not warnings).
StatusOr<Dataset> ReadDatasetOfFlags(const std::string& command);
// The output folder of --out (or `default_dir` when --out is not given),
// checked before the command's work (output_folder.h) with --overwrite; its
// recovery notices printed on stderr as "<command>: note: ...".
StatusOr<OutputFolder> PrepareOutFolder(const std::string& command, const std::string& default_dir,
                                        const std::vector<std::string>& inputs);
// The same for an output folder of another flag (observability --over_time).
StatusOr<OutputFolder> PrepareFolder(const std::string& command, const std::string& dir,
                                     const std::vector<std::string>& inputs);
// The files a scenario reads (itself, if a file, and its pose and IMU files).
std::vector<std::string> ScenarioInputs(const std::string& path_or_name, const Scenario& scenario);
// The RMSE rows of refine's and ekf's tables.
void AddRmseRows(const TruthEvaluation& truth, TextTable* table);

}  // namespace obslam::apps

#endif  // OBSLAM_APPS_COMMANDS_H_
