#include "obslam/core/chi_square.h"

#include <cmath>

#include <glog/logging.h>

namespace obslam {

namespace {

// Regularised lower incomplete gamma P(a, x).
double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    // Series: P = e^{-x} x^a / Gamma(a + 1) sum_n x^n / ((a + 1) ... (a + n)).
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < 1e-16 * std::abs(sum)) break;
    }
    return std::exp(log_prefix) * sum;
  }
  // Continued fraction for Q = 1 - P (modified Lentz).
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double ChiSquareCdf(double x, double k) {
  CHECK_GT(k, 0.0);
  return RegularizedGammaP(0.5 * k, 0.5 * x);
}

double ChiSquareQuantile(double probability, double k) {
  CHECK(probability > 0.0 && probability < 1.0) << probability;
  double lo = 0.0;
  double hi = k + 10.0 * std::sqrt(2.0 * k) + 50.0;
  while (ChiSquareCdf(hi, k) < probability) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareCdf(mid, k) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ChiSquareInterval MeanChiSquareInterval(int dof, int runs, double probability) {
  CHECK(dof > 0 && runs > 0);
  const double k = static_cast<double>(dof) * runs;
  const double tail = 0.5 * (1.0 - probability);
  return {ChiSquareQuantile(tail, k) / runs, ChiSquareQuantile(1.0 - tail, k) / runs};
}

}  // namespace obslam
