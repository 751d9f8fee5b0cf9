#include "obslam/core/resident_memory.h"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace obslam {

std::optional<double> PeakResidentMemoryMb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) != 0) continue;
    std::istringstream fields(line.substr(6));
    double kb = 0.0;
    if (fields >> kb) return kb / 1024.0;
  }
  return std::nullopt;
}

bool ResetPeakResidentMemory() {
  std::ofstream clear_refs("/proc/self/clear_refs");
  clear_refs << "5";
  return static_cast<bool>(clear_refs.flush());
}

PhaseMemory::PhaseMemory(bool enabled) : enabled_(enabled && PeakResidentMemoryMb().has_value()) {}

void PhaseMemory::End(std::string phase) {
  if (!enabled_) return;
  const std::optional<double> peak = PeakResidentMemoryMb();
  if (!peak || !ResetPeakResidentMemory()) {
    enabled_ = false;
    peaks_mb_.clear();
    return;
  }
  peaks_mb_.emplace_back(std::move(phase), *peak);
}

double PhaseMemory::Peak(const std::vector<std::pair<std::string, double>>& peaks_mb) {
  double peak = 0.0;
  for (const auto& phase : peaks_mb) peak = std::max(peak, phase.second);
  return peak;
}

}  // namespace obslam
