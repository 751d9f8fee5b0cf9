// obslam: observability-aware inertial SLAM backend. Dispatches subcommands.

#include <csignal>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <malloc.h>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "commands.h"
#include "flag_parser.h"
#include "flags.h"

namespace obslam::apps {
namespace {

const Command* FindCommand(const std::string& name) {
  for (const Command& c : Commands()) {
    if (name == c.name) return &c;
  }
  return nullptr;
}

void PrintHelp() {
  std::cout << "obslam: factor-graph backend for inertial SLAM with observability diagnostics\n\n"
               "usage: obslam <command> [--flag=value ...]\n"
               "       obslam help <command>   (or obslam <command> --help)\n\n"
               "commands:\n";
  for (const Command& c : Commands()) {
    std::cout << "  " << c.name << std::string(16 - std::min<std::size_t>(15, std::strlen(c.name)), ' ')
              << c.summary << "\n";
  }
  std::cout << "\nConventions: ENU navigation frame, FLU body frame, error state (dp, dv, psi, dm)\n"
               "with C = Exp(-psi) C_hat; see README.md.\n";
}

void PrintCommandHelp(const Command& c) {
  std::cout << "usage: " << c.usage << "\n\n" << c.description << "\n";
  if (c.flags.empty()) return;
  std::cout << "\nflags:\n";
  for (const char* name : c.flags) {
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(name, &info)) continue;
    std::string range;
    for (const FlagRange& r : FlagRanges()) {
      if (info.name != r.name) continue;
      range = std::string(", ") + (r.min_open ? "(" : "[") + RangeNumberText(r.min) + ", " + RangeNumberText(r.max) +
              (r.max_open ? ")" : "]") + (r.unit[0] != '\0' ? " " : "") + r.unit;
    }
    std::cout << "  --" << info.name << "  (" << info.type << range << ", default \"" << info.default_value
              << "\")\n      " << info.description << "\n";
  }
}

int Main(int argc, char** argv) {
  if (argc < 2) {
    PrintHelp();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "help" || name == "--help" || name == "-h") {
    if (argc >= 3) {
      const Command* c = FindCommand(argv[2]);
      if (c == nullptr) return UsageError(std::string("unknown command '") + argv[2] + "'");
      PrintCommandHelp(*c);
    } else {
      PrintHelp();
    }
    return 0;
  }
  const Command* command = FindCommand(name);
  if (command == nullptr) return UsageError("unknown command '" + name + "'");

  const ParsedArguments parsed = ParseCommandArguments(*command, argc, argv, 2);
  if (parsed.help) {
    PrintCommandHelp(*command);
    return 0;
  }
  if (!parsed.error.empty()) return UsageError(parsed.error);
  return command->run();
}

}  // namespace
}  // namespace obslam::apps

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) write(2) then fails with EFBIG, which
  // is reported with the file's name, instead of the process being killed.
  std::signal(SIGXFSZ, SIG_IGN);
  // The EKF's epoch updates allocate matrices of a few MB whose sizes change
  // every epoch; glibc would map and unmap each one (mmap above its
  // threshold, trimming the heap after free), and the page faults of
  // touching fresh pages doubled `obslam ekf`'s time on dense pixel tracks
  // (README: the EKF on pixel tracks). Serving them from the heap and
  // keeping it costs no peak memory: the peak is reached either way.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  return obslam::apps::Main(argc, argv);
}
