#ifndef OBSLAM_TESTS_CORE_IO_TEST_UTILS_H_
#define OBSLAM_TESTS_CORE_IO_TEST_UTILS_H_

// Helpers for the file-format tests: a scratch directory per test, whole-file
// text I/O, random values that exercise shortest-form printing, random
// corruption of a valid file, and a table runner for bad inputs.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "fuzz_utils.h"
#include "obslam/core/message_text.h"
#include "obslam/core/status.h"
#include "obslam/core/time.h"

namespace obslam::testing {

// The EuRoC ASL header of imu.csv (imu_csv.h).
inline constexpr char kImuHeader[] =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

// A fresh directory named after the running test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::path(::testing::TempDir()) /
            ("obslam_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string path() const { return path_.string(); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Doubles of every magnitude up to max_abs (the readers refuse values outside
// their plausible ranges, plausible_ranges.h) and both signs, with full
// 17-digit mantissas, plus the values printing gets wrong most easily.
inline double RandomDouble(std::mt19937* rng, double max_abs = 10.0) {
  const double special[] = {0.0, -0.0, 1.0, 0.1, 1e-300, -max_abs, max_abs, 5e-324, 2.2250738585072014e-308,
                            std::nextafter(max_abs, 0.0)};
  const std::uint32_t pick = (*rng)() % 16;
  if (pick < std::size(special)) return special[pick];
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, static_cast<int>(std::floor(std::log10(max_abs))));
  return mantissa(*rng) * std::pow(10.0, exponent(*rng));
}

inline Eigen::Vector3d RandomVector(std::mt19937* rng, double max_abs = 10.0) {
  return {RandomDouble(rng, max_abs), RandomDouble(rng, max_abs), RandomDouble(rng, max_abs)};
}

inline Eigen::Quaterniond RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized();
}

// Strictly increasing times from `start`, with steps of 1 ns to 1 s.
inline std::vector<TimeNs> RandomTimes(std::mt19937* rng, std::size_t count, TimeNs start) {
  std::vector<TimeNs> t(count);
  std::uniform_int_distribution<TimeNs> step(1, kNanosecondsPerSecond);
  for (std::size_t k = 0; k < count; ++k) t[k] = (k == 0 ? start : t[k - 1] + step(*rng));
  return t;
}

// Writes `trials` corruptions of `valid` to `path` and reads each with `read`;
// asserts that every rejection message starts with the path, holds nothing
// raw from the file and is short. Returns how many were accepted (`read`
// checks what it accepts).
inline int FuzzReader(const std::string& valid, const std::string& path, int trials,
                      std::uint32_t seed, const std::function<Status(const std::string&)>& read,
                      std::string (*corrupt)(std::string, std::mt19937*) = Corrupt) {
  std::mt19937 rng(seed);
  int accepted = 0;
  for (int trial = 0; trial < trials; ++trial) {
    WriteText(path, corrupt(valid, &rng));
    const Status status = read(path);
    if (status.ok()) {
      ++accepted;
    } else {
      // Named by the file, nothing raw from the file, nothing long.
      EXPECT_EQ(status.message().rfind(path, 0), 0u) << status.message();
      EXPECT_EQ(EscapeForMessage(status.message()), status.message());
      EXPECT_LT(status.message().size(), path.size() + 400) << status.message();
    }
  }
  return accepted;
}

// One bad input: the file text, the ":LINE:" (or ": " for the whole file)
// that must follow the path in the message, and text the message must hold.
struct BadInput {
  std::string text;
  std::string location;
  std::string expected;
};

// Writes each bad input to `path`, reads it with `read`, and checks that it
// is rejected with a message that starts with the path, names the location
// and holds the expected text.
inline void ExpectRejected(const std::vector<BadInput>& cases, const std::string& path,
                           const std::function<Status(const std::string&)>& read) {
  for (const BadInput& c : cases) {
    WriteText(path, c.text);
    const Status status = read(path);
    ASSERT_FALSE(status.ok()) << "accepted:\n" << c.text;
    const std::string& message = status.message();
    EXPECT_EQ(message.rfind(path + c.location, 0), 0u)
        << "message: " << message << "\nexpected to start with: " << path << c.location;
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "message: " << message << "\nexpected: " << c.expected;
  }
}

}  // namespace obslam::testing

#endif  // OBSLAM_TESTS_CORE_IO_TEST_UTILS_H_
