#ifndef OBSLAM_SOLVER_SRC_REFINE_ROUNDS_H_
#define OBSLAM_SOLVER_SRC_REFINE_ROUNDS_H_

// What refine's rounds after the first solve share (refine.cc,
// noise_estimation.cc): solving a rebuilt problem again from the solution, and
// the outlier tracks at a solution.

#include <map>
#include <memory>
#include <set>
#include <string>

#include "obslam/core/status.h"
#include "obslam/solver/refine.h"
#include "information_at_solution.h"

namespace obslam::internal {

// Replaces r's converged problem by `again`, built from the same keyframes,
// and solves it from there; the reports add up. When that solve does not
// converge, r keeps its problem and solution, with a warning naming `why`
// (the iterations spent count all the same); returns whether it converged.
bool SolveAgain(std::unique_ptr<SmootherProblem> again, const RefineOptions& options, const std::string& why,
                RefineResult* r);

// Solves r's problem on from its solution, to `options`' tolerances, with
// neither an initialisation nor a stop on the forecast; the reports add up.
// Returns whether it converged (r->solve says so as well); when not, the
// problem is where the solve left it and r->solve has a warning naming
// `why`.
bool SolveOn(const RefineOptions& options, const std::string& why, RefineResult* r);

// The cost decrease (chi-square / 2) below which a solve to `options`
// tolerances stops, at cost `cost`: below negligible_cost_change and 1e-6 of
// the cost (batch_smoother.cc's rule), or below function_tolerance of the
// cost (Ceres' own). A solution whose Gauss-Newton step would lower the cost
// by less (InformationAtSolution::GaussNewtonDecrease) needs no more solving.
double ConvergedBelow(const SmootherOptions& options, double cost);

// The information at r's solution, converged to `options`' tolerance: `at`
// when it holds there (else computed there), when its Gauss-Newton step would
// lower the cost by less than ConvergedBelow, or when it factored only with a
// shift (no decrease to judge by: the solution is taken as it is). Else that step is taken from
// its factor (InformationAtSolution::TakeGaussNewtonStep), and when it did
// not lower the cost, or its model error — the next step's forecast
// (batch_smoother.cc) — is not below the tolerance either, solving goes on
// from there (SolveOn); the information is computed again at the end.
// Where a solve stopped on a forecast that did not hold, or the last round's
// tolerance is looser than the final one, this finishes the work for one
// factorization and no solve. Sets r->solve's termination, and converged,
// when the solution is settled without a solve, and says so on stderr with
// progress; r->solve.converged is false
// when the solve did not converge.
StatusOr<std::unique_ptr<InformationAtSolution>> SettledInformation(const RefineOptions& options,
                                                                    std::unique_ptr<InformationAtSolution> at,
                                                                    RefineResult* r);

// The pixel tracks the pixel noise does not explain at p's solution — a
// frontend's mismatches: a track's chi-square, the sum of its whitened
// squared residuals over its n pixels, above the 99.9% point of
// chi-square(2n - 3) (3 landmark coordinates fitted to them).
// Of them, Clear() are those whose chi-square per degree of freedom exceeds
// kClearOutlierChiSquare as well: a consistent track's does with
// probability under 2e-3 (one degree of freedom) and under 1e-8 from six,
// while a track displaced by 10 px at 1 px noise has about 100. On EuRoC
// V1_02 no consistent track exceeded it, even with the IMU's variance 24
// times too small (4 to 5 of 2,600-2,900 above 3); of its 5% displaced
// tracks, 137 of the 148 rejected exceed it at the first solution.
inline constexpr double kClearOutlierChiSquare = 10.0;
struct TrackTest {
  std::set<int> outliers;  // track ids
  std::map<int, double> outlier_chi_square_per_dof;
  int tracks = 0;
  double chi_square_per_dof = 0.0;  // over every track
  // The clear outliers, the threshold scaled by the camera's variance factor
  // when that is above 1 (a stated pixel noise too small inflates every
  // track's chi-square by it).
  std::set<int> Clear(double camera_variance_factor = 1.0) const;
};
// None without pixel tracks.
TrackTest OutlierTracks(const SmootherProblem& p);

// More tracks than this share failing the test says that the pixel noise of
// dataset.yaml is too small for the residuals, not that the tracks are wrong:
// none is rejected.
inline constexpr double kMaxOutlierShare = 0.5;

// The landmark slots of p's tracks `ids`.
std::set<int> SlotsOf(const SmootherProblem& p, const std::set<int>& ids);

// The dataset without the pixels of `tracks`.
Dataset WithoutTracks(const Dataset& dataset, const std::set<int>& tracks);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_REFINE_ROUNDS_H_
