// obslam: observability-aware inertial SLAM backend. Dispatches subcommands.

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "commands.h"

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
    std::cout << "  --" << info.name << "  (" << info.type << ", default \"" << info.default_value
              << "\")\n      " << info.description << "\n";
  }
}

// The flag name of "--name=value", "-name", "--noname" (bool), or "" if `arg`
// is not a flag.
std::string FlagName(const std::string& arg) {
  if (arg.size() < 2 || arg[0] != '-') return "";
  std::string name = arg.substr(arg[1] == '-' ? 2 : 1);
  return name.substr(0, name.find('='));
}

bool Accepts(const Command& c, const std::string& name) {
  for (const char* f : c.flags) {
    if (name == f) return true;
    gflags::CommandLineFlagInfo info;
    if (name == std::string("no") + f && gflags::GetCommandLineFlagInfo(f, &info) &&
        info.type == "bool") {
      return true;
    }
  }
  return false;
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

  std::vector<char*> args = {argv[0]};
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h" || arg == "-help") {
      PrintCommandHelp(*command);
      return 0;
    }
    const std::string flag = FlagName(arg);
    if (!flag.empty() && !Accepts(*command, flag)) {
      return UsageError("obslam " + name + " has no flag --" + flag);
    }
    args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  char** p = args.data();
  gflags::ParseCommandLineFlags(&n, &p, /*remove_flags=*/true);
  if (n > 1) return UsageError(std::string("unexpected argument '") + p[1] + "'");
  return command->run();
}

}  // namespace
}  // namespace obslam::apps

int main(int argc, char** argv) {
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  return obslam::apps::Main(argc, argv);
}
