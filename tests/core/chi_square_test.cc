#include "obslam/core/chi_square.h"

#include <cmath>

#include <gtest/gtest.h>

namespace obslam {
namespace {

TEST(ChiSquare, QuantilesMatchTables) {
  // Standard table values (Abramowitz & Stegun 26.2; NIST).
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1.0), 3.841459, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 3.0), 7.814728, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 3.0), 0.215795, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.9999, 3.0), 21.107534, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.025, 150.0), 117.9845, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 150.0), 185.8004, 1e-3);
}

TEST(ChiSquare, CdfIsTheClosedFormForTwoDegrees) {
  // chi2(2) is exponential: CDF 1 - e^{-x/2}, on both sides of the series /
  // continued-fraction split.
  for (double x : {0.01, 0.5, 1.9, 2.1, 10.0, 60.0}) EXPECT_NEAR(ChiSquareCdf(x, 2.0), 1.0 - std::exp(-0.5 * x), 1e-13) << x;
  for (double p : {0.001, 0.3, 0.5, 0.99}) EXPECT_NEAR(ChiSquareCdf(ChiSquareQuantile(p, 7.0), 7.0), p, 1e-10) << p;
}

TEST(ChiSquare, MeanIntervalNarrowsWithRuns) {
  const ChiSquareInterval one = MeanChiSquareInterval(3, 1);
  EXPECT_NEAR(one.lower, 0.215795, 1e-5);
  EXPECT_NEAR(one.upper, 9.348404, 1e-5);
  const ChiSquareInterval fifty = MeanChiSquareInterval(3, 50);
  EXPECT_NEAR(fifty.lower, 117.9845 / 50, 1e-4);
  EXPECT_NEAR(fifty.upper, 185.8004 / 50, 1e-4);
}

}  // namespace
}  // namespace obslam
