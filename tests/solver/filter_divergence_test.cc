#include "obslam/solver/filter_divergence.h"

#include <gtest/gtest.h>

namespace obslam {
namespace {

constexpr TimeNs kT0 = 1'000'000'000;

TimeNs At(double s) { return kT0 + FromSeconds(s); }

TEST(FilterDivergenceMonitor, MostObservationsRejectedInAWindowIsLost) {
  FilterDivergenceMonitor m(kT0);
  for (int k = 0; k <= 20; ++k) m.AddEpoch(At(k), 3, 0, 9.0);  // consistent: NIS 3 each
  EXPECT_FALSE(m.lost());
  // From 21 s on two of three are rejected: lost once the window's share passes a half.
  for (int k = 21; k <= 40 && !m.lost(); ++k) m.AddEpoch(At(k), 3, 2, 3.0);
  ASSERT_TRUE(m.lost());
  EXPECT_GT(m.lost()->at_s, 21.0);
  EXPECT_LT(m.lost()->at_s, 31.0);
  EXPECT_NE(m.lost()->why.find("rejected"), std::string::npos);
  const double first = m.lost()->at_s;
  for (int k = 41; k <= 60; ++k) m.AddEpoch(At(k), 3, 0, 9.0);
  EXPECT_EQ(m.lost()->at_s, first) << "the first time is kept";
}

TEST(FilterDivergenceMonitor, NisFarOutsideItsBoundsIsLostNisJustAboveIsNot) {
  FilterDivergenceMonitor slightly(kT0), far(kT0);
  for (int k = 0; k <= 30; ++k) {
    slightly.AddEpoch(At(k), 3, 0, 3 * 6.0);  // mean NIS 6: inconsistent, not lost
    far.AddEpoch(At(k), 3, 0, 3 * 40.0);
  }
  EXPECT_FALSE(slightly.lost());
  ASSERT_TRUE(far.lost());
  EXPECT_NE(far.lost()->why.find("mean NIS"), std::string::npos);
}

TEST(FilterDivergenceMonitor, TooFewObservationsAreNoEvidence) {
  FilterDivergenceMonitor m(kT0);
  for (int k = 0; k <= 100; k += 20) m.AddEpoch(At(k), 1, 1, 0.0);  // one rejected per 20 s
  EXPECT_FALSE(m.lost());
}

TEST(FilterDivergenceMonitor, MostPixelTracksFailingTheirInitialisationIsLostAFewAtTheStartAreNot) {
  // No in-state updates at all: only the tracks' tests can tell.
  FilterDivergenceMonitor start(kT0, 2), lost(kT0, 2), mismatches(kT0, 2);
  FilterDivergenceMonitor::EpochCounts first;  // 4 of the first 6 tests fail
  first.tracks_tested = 6;
  first.tracks_rejected = 4;
  start.AddEpoch(At(0.1), first);
  EXPECT_FALSE(start.lost());
  for (int k = 0; k < 20; ++k) {
    FilterDivergenceMonitor::EpochCounts c;
    c.tracks_tested = 3;
    c.tracks_rejected = 2;
    lost.AddEpoch(At(0.1 * k), c);
    c.tracks_rejected = 1;  // a third: a frontend's mismatches, not a lost filter
    c.observations = c.unscored = 20;
    mismatches.AddEpoch(At(0.1 * k), c);
  }
  ASSERT_TRUE(lost.lost());
  EXPECT_NE(lost.lost()->why.find("pixel tracks"), std::string::npos) << lost.lost()->why;
  EXPECT_FALSE(mismatches.lost());
}

}  // namespace
}  // namespace obslam
