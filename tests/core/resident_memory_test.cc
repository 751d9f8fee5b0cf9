// PhaseMemory: each phase's peak resident memory, the reset between phases
// making a later, smaller phase report its own peak and not the process's.

#include "obslam/core/resident_memory.h"

#include <sys/mman.h>

#include <cstddef>

#include <gtest/gtest.h>

namespace obslam {
namespace {

// Maps and touches `mb` megabytes, then unmaps them: resident while they
// are touched, returned to the system at once (an allocator, ASan's among
// them, may keep freed memory).
void Touch(std::size_t mb) {
  const std::size_t size = mb << 20;
  void* block = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(block, MAP_FAILED);
  auto* bytes = static_cast<volatile char*>(block);
  for (std::size_t i = 0; i < size; i += 4096) bytes[i] = 1;
  ASSERT_EQ(munmap(block, size), 0);
}

TEST(PhaseMemory, EachPhaseReportsItsOwnPeak) {
  if (!PeakResidentMemoryMb() || !ResetPeakResidentMemory()) GTEST_SKIP() << "no /proc/self peak resident memory";
  PhaseMemory memory(true);
  Touch(1);
  memory.End("small");
  Touch(160);
  memory.End("large");
  Touch(1);
  memory.End("small again");
  const auto& peaks = memory.peaks_mb();
  ASSERT_EQ(peaks.size(), 3u);
  EXPECT_EQ(peaks[1].first, "large");
  EXPECT_GT(peaks[1].second, peaks[0].second + 150.0);
  EXPECT_LT(peaks[2].second, peaks[1].second - 150.0) << "the large phase's peak was reset";
}

TEST(PhaseMemory, DisabledRecordsNothingAndKeepsTheProcessPeak) {
  const std::optional<double> before = PeakResidentMemoryMb();
  if (!before) GTEST_SKIP() << "no /proc/self peak resident memory";
  Touch(120);
  const double peak = PeakResidentMemoryMb().value();
  PhaseMemory memory(false);
  memory.End("phase");
  EXPECT_TRUE(memory.peaks_mb().empty());
  EXPECT_GE(PeakResidentMemoryMb().value(), peak);
}

}  // namespace
}  // namespace obslam
