#ifndef OBSLAM_TESTS_APPS_CLI_RUNNER_H_
#define OBSLAM_TESTS_APPS_CLI_RUNNER_H_

// Runs the built `obslam` executable as a user would, capturing its exit code,
// standard output and standard error; and edits the files of the datasets it
// writes.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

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

// A YAML file's `key: value` line with the value divided by `divisor` (the
// first such line).
inline void DivideYamlValue(const std::string& path, const std::string& key, double divisor) {
  std::string text = ReadAll(path);
  const std::size_t at = text.find(key + ": ");
  ASSERT_NE(at, std::string::npos) << key;
  const std::size_t begin = at + key.size() + 2;
  std::size_t end = begin;
  const double value = std::stod(text.substr(begin), &end);
  text.replace(begin, end, std::to_string(value / divisor));
  std::ofstream(path) << text;
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_APPS_CLI_RUNNER_H_
