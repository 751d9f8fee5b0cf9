#ifndef OBSLAM_BENCHMARKS_BENCHMARK_UTILS_H_
#define OBSLAM_BENCHMARKS_BENCHMARK_UTILS_H_

// Timing and memory figures for the benchmark programs: medians of repeated
// runs (the machines are shared and noisy) and the process's peak resident set.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <vector>

namespace obslam::benchmarks {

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

// Peak resident set size of this process so far [MB].
inline double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

}  // namespace obslam::benchmarks

#endif  // OBSLAM_BENCHMARKS_BENCHMARK_UTILS_H_
