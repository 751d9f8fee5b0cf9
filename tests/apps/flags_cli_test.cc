// The command line in obslam's words: negative numbers after a space, values
// of the wrong type or out of range, missing values, repeated flags and stray
// arguments are usage errors (exit status 2) that name the flag; nothing is
// written.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace obslam {
namespace {

using testing::RunObslam;

struct UsageCase {
  std::string args;
  std::string message;  // the first line of stderr after "obslam: "
};

TEST(FlagsCli, BadValuesAreUsageErrorsNamingTheFlag) {
  const std::string dir = testing::FreshTempDir("flags");
  const std::string ds = " --dataset " + dir + "/ds --out " + dir + "/o";
  const std::vector<UsageCase> cases = {
      // Negative numbers after a space are values (issue 11: "has no flag --1").
      {"ekf" + ds + " --landmark_window_s -1",
       "--landmark_window_s: must lie in [0, 1e6] s, got -1 (a time since the last observation; 0 keeps every "
       "landmark)"},
      {"simulate --scenario paper-case-2 --out " + dir + "/o --seed -1",
       "--seed: must lie in [0, 9.2e18], got -1 (a seed is a non-negative integer)"},
      {"refine" + ds + " --max_iterations -1", "--max_iterations: must lie in [1, 1e6], got -1 (Levenberg-Marquardt iterations)"},
      {"ekf" + ds + " --nis_gate -0.5",
       "--nis_gate: must lie in [0, 1), got -0.5 (a chi-square probability; 0 turns the gate off)"},
      {"ekf" + ds + " --nis_gate=-.5", "--nis_gate: must lie in [0, 1), got -.5 (a chi-square probability; 0 turns the gate off)"},
      // Values gflags could not parse (issue 11: exit 1, gflags' words).
      {"refine" + ds + " --max_iterations abc", "--max_iterations: expected an integer, got 'abc'"},
      {"refine" + ds + " --max_iterations=99999999999",
       "--max_iterations: integer out of range [-2147483648, 2147483647], got '99999999999'"},
      {"refine" + ds + " --max_iterations=2.5", "--max_iterations: expected an integer, got '2.5'"},
      {"refine" + ds + " --covariance=maybe", "--covariance: expected true or false, got 'maybe'"},
      {"ekf" + ds + " --nis_gate=abc", "--nis_gate: expected a number, got 'abc'"},
      {"ekf" + ds + " --nis_gate=", "--nis_gate: expected a number, got ''"},
      // Non-finite numbers (issue 11: "--landmark_window_s=nan says must not be negative").
      {"ekf" + ds + " --landmark_window_s=nan", "--landmark_window_s: must be a finite number, got 'nan'"},
      {"ekf" + ds + " --landmark_window_s=inf", "--landmark_window_s: must be a finite number, got 'inf'"},
      {"ekf" + ds + " --landmark_window_s=1e300",
       "--landmark_window_s: must lie in [0, 1e6] s, got 1e300 (a time since the last observation; 0 keeps every "
       "landmark)"},
      {"gauge --dataset " + dir + "/ds --rank_tol 1",
       "--rank_tol: must lie in (0, 1), got 1 (a tolerance relative to the largest singular value)"},
      {"bench --runs 1 --out " + dir + "/o", "--runs: must lie in [2, 10000], got 1 (Monte-Carlo runs)"},
      // Missing values, repeats, stray and unknown arguments.
      {"refine" + ds + " --max_iterations", "--max_iterations needs a value (--max_iterations=VALUE)"},
      {"refine --dataset --out " + dir + "/o", "--dataset needs a value (--dataset=VALUE)"},
      {"refine" + ds + " --out " + dir + "/p", "--out given twice"},
      {"refine" + ds + " -1", "unexpected argument '-1' (a value follows its flag: --flag=-1 or --flag -1)"},
      {"refine" + ds + " --quiet false",
       "unexpected argument 'false' (a bool flag takes no separate value: write --quiet=false)"},
      {"refine" + ds + " extra", "unexpected argument 'extra'"},
      {"refine" + ds + " --seed 3", "obslam refine has no flag --seed (obslam help refine lists its flags)"},
      {"refine" + ds + " --noseed", "obslam refine has no flag --noseed (obslam help refine lists its flags)"},
      // Long values are cut in messages, binary bytes escaped.
      {"gauge --dataset " + dir + "/ds --format " + std::string(3000, 'x'),
       "--format must be text or json, got '" + std::string(40, 'x') + "...'"},
      {"refine" + ds + " \"$(printf -- '--\\033[2Jclear')\"", "obslam refine has no flag --\\x1b[2Jclear (obslam help refine lists its flags)"},
  };
  for (const UsageCase& c : cases) {
    const auto r = RunObslam(c.args, "flags");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.substr(0, r.err.find('\n')), "obslam: " + c.message) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
  std::filesystem::remove_all(dir);
}

TEST(FlagsCli, ValuesAfterASpaceAndBoolFormsAreAccepted) {
  const std::string dir = testing::FreshTempDir("flags_ok");
  const auto sim = RunObslam("simulate --scenario paper-case-2 --seed 3 --noquiet --exact_initial --out " + dir + "/ds",
                             "flags_sim");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.err.find("simulate: writing"), std::string::npos) << sim.err;
  const auto r = RunObslam("ekf --dataset " + dir + "/ds --out " + dir + "/e --nis_gate 0.999 --landmark_window_s 2.5 "
                           "-quiet --variant=fej",
                           "flags_ekf");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto help = RunObslam("help ekf", "flags_help");
  EXPECT_NE(help.out.find("--landmark_window_s  (double, [0, 1e6] s, default \"0\")"), std::string::npos) << help.out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obslam
