#ifndef OBSLAM_CORE_BUILTIN_SCENARIOS_H_
#define OBSLAM_CORE_BUILTIN_SCENARIOS_H_

// The scenario files of scenarios/ compiled into the library, so that
// `obslam demo` and `--scenario paper-case-2` work from any directory.

#include <string>
#include <vector>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"

namespace obslam {

struct BuiltinScenario {
  const char* name;  // file name without .yaml, e.g. "paper-case-2"
  const char* yaml;
};

const std::vector<BuiltinScenario>& BuiltinScenarios();

// A scenario file path, or the name of a built-in scenario when no such file
// exists.
StatusOr<Scenario> LoadScenario(const std::string& path_or_name);

}  // namespace obslam

#endif  // OBSLAM_CORE_BUILTIN_SCENARIOS_H_
