#ifndef OBSLAM_TESTS_APPS_CLI_RUNNER_H_
#define OBSLAM_TESTS_APPS_CLI_RUNNER_H_

// Runs the built `obslam` executable as a user would, capturing its exit code,
// standard output and standard error.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace obslam::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh empty directory under the system temp dir.
inline std::string FreshTempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("obslam_cli_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// `args` is appended to the executable path as shell words.
inline CliResult RunObslam(const std::string& args, const std::string& tag) {
  const std::string dir = FreshTempDir("run_" + tag);
  const std::string out = dir + "/stdout";
  const std::string err = dir + "/stderr";
  const std::string command = std::string(OBSLAM_BINARY_DIR) + "/obslam " + args + " >" + out +
                              " 2>" + err;
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  std::filesystem::remove_all(dir);
  return r;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_APPS_CLI_RUNNER_H_
