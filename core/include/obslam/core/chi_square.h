#ifndef OBSLAM_CORE_CHI_SQUARE_H_
#define OBSLAM_CORE_CHI_SQUARE_H_

// The chi-square distribution with k degrees of freedom, for innovation gates
// and consistency bounds: CDF P(k/2, x/2) (the regularised lower incomplete
// gamma function, by its series below x/2 < k/2 + 1 and its continued
// fraction above, Numerical Recipes' split) and its quantile by bisection.
// Bounds for an average NEES of dimension d over N runs: the quantiles of
// chi2(N d) divided by N.

namespace obslam {

double ChiSquareCdf(double x, double k);
// x with ChiSquareCdf(x, k) = probability, 0 < probability < 1.
double ChiSquareQuantile(double probability, double k);

// The central interval holding `probability` of the mean of `runs`
// independent chi-square(dof) draws (the average NEES of `runs` Monte-Carlo
// runs of a consistent estimator): quantiles of chi2(runs dof) / runs.
struct ChiSquareInterval {
  double lower = 0.0;
  double upper = 0.0;
};
ChiSquareInterval MeanChiSquareInterval(int dof, int runs, double probability = 0.95);

}  // namespace obslam

#endif  // OBSLAM_CORE_CHI_SQUARE_H_
