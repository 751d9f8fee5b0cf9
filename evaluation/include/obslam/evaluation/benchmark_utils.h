#ifndef OBSLAM_EVALUATION_BENCHMARK_UTILS_H_
#define OBSLAM_EVALUATION_BENCHMARK_UTILS_H_

// Timing and memory figures for the benchmark programs: medians of repeated
// runs (the machines are shared and noisy) and the process's peak resident set.

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>
#include <vector>

namespace obslam::evaluation {

// Median wall time [s] of up to `runs` calls of f, stopping early once the
// calls so far took `budget_s` in total (at least one call).
inline double MedianSecondsWithin(int runs, double budget_s, const std::function<void()>& f) {
  std::vector<double> t;
  double total = 0.0;
  for (int i = 0; i < runs && (i == 0 || total < budget_s); ++i) {
    const auto start = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    total += t.back();
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Median wall time [s] of `runs` calls of f.
inline double MedianSeconds(int runs, const std::function<void()>& f) {
  return MedianSecondsWithin(runs, std::numeric_limits<double>::infinity(), f);
}

// The least-squares slope of log y against log x (1: linear scaling); NaN
// with fewer than two points.
inline double LogLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) mx += std::log(x[i]) / n, my += std::log(y[i]) / n;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxy / sxx;
}

// Peak resident set size of this process so far [MB].
inline double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Runs f in a forked child process, so that the peak RSS it measures
// (PeakRssMb) is its own, and returns its result, sent back through a pipe;
// nullopt if the child did not deliver one.
template <typename F>
auto InChildProcess(const F& f) -> std::optional<decltype(f())> {
  using Result = decltype(f());
  static_assert(std::is_trivially_copyable_v<Result>, "the result crosses a pipe as bytes");
  int fds[2];
  if (pipe(fds) != 0) return std::nullopt;
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return std::nullopt;
  }
  if (pid == 0) {
    close(fds[0]);
    const Result r = f();
    const ssize_t written = write(fds[1], &r, sizeof(Result));
    _exit(written == static_cast<ssize_t>(sizeof(Result)) ? 0 : 1);
  }
  close(fds[1]);
  Result r;
  const ssize_t got = read(fds[0], &r, sizeof(Result));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof(Result))) return std::nullopt;
  return r;
}

}  // namespace obslam::evaluation

#endif  // OBSLAM_EVALUATION_BENCHMARK_UTILS_H_
