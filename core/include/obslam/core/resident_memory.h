#ifndef OBSLAM_CORE_RESIDENT_MEMORY_H_
#define OBSLAM_CORE_RESIDENT_MEMORY_H_

// The process's resident memory as Linux reports it (/proc/self/status), for
// the peak of each phase of a long computation (refine's summary.json:
// peak_memory_mb). Elsewhere the figures are missing, not wrong.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace obslam {

// VmHWM: the peak resident set [MB] since the process started or since the
// last ResetPeakResidentMemory; nullopt where /proc/self/status has none.
std::optional<double> PeakResidentMemoryMb();

// Sets the peak to the current resident set (5 into /proc/self/clear_refs);
// false where that is not permitted. Process-wide; getrusage's ru_maxrss
// follows it only partly (the kernel also keeps the peak it saw when a thread
// exited).
bool ResetPeakResidentMemory();

// The peak resident memory of consecutive phases: End(name) records the
// peak since the previous End (the first phase's since the process started)
// and resets it, so the phases' maximum is the process's peak. Disabled, or
// where the peak cannot be read or reset, it records nothing and resets
// nothing.
class PhaseMemory {
 public:
  explicit PhaseMemory(bool enabled);

  void End(std::string phase);
  // (phase, peak [MB]) in order; empty when disabled or unavailable.
  const std::vector<std::pair<std::string, double>>& peaks_mb() const { return peaks_mb_; }
  // The largest of them: the peak over the phases (0 without any).
  static double Peak(const std::vector<std::pair<std::string, double>>& peaks_mb);

 private:
  bool enabled_;
  std::vector<std::pair<std::string, double>> peaks_mb_;
};

}  // namespace obslam

#endif  // OBSLAM_CORE_RESIDENT_MEMORY_H_
