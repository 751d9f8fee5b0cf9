#ifndef OBSLAM_SOLVER_NOISE_CONSISTENCY_H_
#define OBSLAM_SOLVER_NOISE_CONSISTENCY_H_

// How well each sensor's stated noise (dataset.yaml) explains its residuals at
// the smoother's solution: variance component estimation (Förstner 1979; Koch,
// "Parameter Estimation and Hypothesis Testing in Linear Models", 1999, 3.6).
//
// The residuals r_i are whitened by the stated noise. If a group g's true
// noise covariance is sigma_g^2 times the stated one, then at the least-squares
// solution its chi-square
//   Omega_g = sum_{i in g} |r_i|^2
// has expectation sigma_g^2 r_g, with the group's redundancy
//   r_g = n_g - sum_{i in g} tr(J_i A^{-1} J_i^T),   A = J^T J,
// n_g its residual count and J_i the rows of residual block i. The traces
// (leverages) are the share of each residual the solution absorbs; over every
// group they add up to the number of parameters. So
//   sigma_g^2 = Omega_g / r_g
// estimates the group's variance factor: 1 when the stated noise fits, 4 when
// the true noise is twice the stated sigma. Reweighting each group by it and
// solving again until the factors settle at 1 is the iterated estimate
// (refine.h: NoiseModel::kEstimated).
//
// A real IMU on a flying vehicle is noisier than its datasheet (vibration) and
// a frontend's pixels than the detector's nominal accuracy; the IMU group's
// factor is what says so. Robust losses: r_i and J_i are Ceres' corrected
// ones at the solution (for Huber, sqrt(rho') r_i: the IRLS weights).
//
// A^{-1} is needed only on blocks a residual couples, which the selected
// inverse of the covariance computation gives (selected_inverse.h): a
// group's leverages add up to tr(A^{-1} A_g), A_g the Gram matrix of its rows
// (normal_matrix.h), one lookup per entry of A_g after one factorization.

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/solver/factor_kind.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

// The groups of factors that share one noise model.
enum class NoiseGroup {
  kImu,             // kImu: accel_noise and gyro_noise
  kBiasRandomWalk,  // kBiasRandomWalk: the bias random walks
  kCamera,          // kLandmark, kKnownLandmark: the camera's noise (pixel_noise, ...)
  kPositionFix,     // kPositionFix: the fixes' noise
  kPriors,          // kBiasPrior, kStatePrior, kLandmarkPrior: the priors' variances
};
inline constexpr NoiseGroup kAllNoiseGroups[] = {NoiseGroup::kImu, NoiseGroup::kBiasRandomWalk, NoiseGroup::kCamera,
                                                 NoiseGroup::kPositionFix, NoiseGroup::kPriors};

// summary.json's key: "imu", "bias_random_walk", "camera", "position_fixes", "priors".
std::string ToString(NoiseGroup group);
bool FromString(std::string_view text, NoiseGroup* group);
NoiseGroup GroupOf(FactorKind kind);

struct NoiseGroupFit {
  NoiseGroup group = NoiseGroup::kImu;
  int residuals = 0;        // n_g: residual rows
  double chi_square = 0.0;  // Omega_g
  double redundancy = 0.0;  // r_g
  // Omega_g / r_g; NaN when r_g is not positive.
  double VarianceFactor() const;
};

struct NoiseConsistency {
  std::vector<NoiseGroupFit> groups;  // those with factors, in kAllNoiseGroups' order
  double shift = 0.0;                 // of the factorization (marginal_covariance.h)
  double seconds = 0.0;
  const NoiseGroupFit* Find(NoiseGroup group) const;
};

// At the current values of `problem` (its solution). The camera group leaves
// out the observations of the landmark slots in `excluded` (outlier tracks,
// whose residuals would inflate the camera's factor; they still shape the
// solution).
StatusOr<NoiseConsistency> ComputeNoiseConsistency(SmootherProblem* problem, int num_threads = 2,
                                                   const std::set<int>& excluded = {});

// The noise of `group` in `dataset` multiplied by sigma_factor (its variance
// by the square): the per-sample sigmas of the IMU's white noise, the bias
// random walks, the camera's noise (every model's), each position fix's sigma;
// kPriors is not scaled (a prior is the user's statement, not a sensor's).
void ScaleNoise(NoiseGroup group, double sigma_factor, Dataset* dataset);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_NOISE_CONSISTENCY_H_
