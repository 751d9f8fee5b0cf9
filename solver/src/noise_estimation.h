#ifndef OBSLAM_SOLVER_SRC_NOISE_ESTIMATION_H_
#define OBSLAM_SOLVER_SRC_NOISE_ESTIMATION_H_

// refine's NoiseModel::kEstimated (refine.h): the iterated variance component
// estimate (noise_consistency.h) of the IMU's and the camera's noise. Each
// round scales a group's stated sigmas by the square root of its variance
// factor at the solution and solves again from it (states, biases and
// landmarks), until every factor is 1 within kNoiseSettled. The camera's
// factor leaves out the tracks judged outliers at each solution (which
// refine's rejection then removes): with 5% of EuRoC's tracks displaced they
// would otherwise triple the camera's sigma.
//
// Per group the search runs in log space: x = log of the variance scale
// applied, g(x) = log of the variance factor at the solution there, and the
// estimate is the root of g. The plain step x + g converges linearly (on
// EuRoC each leaves 20-30% of the log factor); from the second round on the
// secant through the last two points is taken instead, when it goes the
// plain step's way and at most kMaxSecantGain times as far.

#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/solver/noise_consistency.h"
#include "obslam/solver/refine.h"
#include "information_at_solution.h"

namespace obslam::internal {

// The groups kEstimated scales: the sensors that measure the flight densely.
// The bias random walk and the position fixes keep theirs (their redundancy
// is small, and a variance factor estimated from few residuals swings from
// round to round); the priors are statements, not sensors.
inline constexpr NoiseGroup kEstimatedGroups[] = {NoiseGroup::kImu, NoiseGroup::kCamera};
inline constexpr double kMaxSecantGain = 3.0;

class NoiseEstimation {
 public:
  NoiseEstimation();

  // Rounds from r's converged solution, at most kNoiseRounds; `weighted` is
  // the dataset r's problem was built from (less the tracks of *rejected),
  // and gets the noise of the last converged solve. With `rejected`, each
  // round adds the clear outliers at its solution (TrackTest::Clear at the
  // camera's fitted variance factor) to *rejected and solves without them,
  // unless more than kMaxOutlierShare of the tracks fail the test there, or
  // a keyframe would see none but them. Displaced tracks pull the solution,
  // and the IMU's residuals with it: on EuRoC V1_02 stereo with 5% of its
  // tracks displaced, the IMU's sigma went to 14.4 times the stated one with
  // them, and back to 7.0 once they were rejected after the rounds, two
  // rounds more. The caller judges every track again at the final solution
  // (refine.cc's SettlePixelTracks): this decides no track for good.
  Status Run(const RefineOptions& options, Dataset* weighted, RefineResult* r, std::set<int>* rejected = nullptr);
  // The problem changed (tracks rejected), and with it g: the next Run's
  // first step is a plain one from the scales reached.
  void Restart();
  // RefineResult::noise_scales (the groups r's problem has factors of) and a
  // warning for each sigma the estimate changed.
  void Report(RefineResult* r) const;
  // The information (factored) at the last fit's solution, for the
  // covariances when nothing moved since (InformationAtSolution::IsAt).
  std::unique_ptr<InformationAtSolution> TakeInformation() { return std::move(information_); }
  // Frees it before a solve that moves the solution.
  void DropInformation() { information_.reset(); }

 private:
  struct Search {
    double x = 0.0;
    std::optional<std::pair<double, double>> last;  // (x, g) of the previous round
    double Next(double g) const;                    // the next x, given g at x
  };
  // The sigma factor by which each group's noise changes at the solution
  // fitted (1: settled, or not estimated); advances the searches.
  std::vector<double> Steps(const NoiseConsistency& fit);

  std::vector<Search> search_;  // per kEstimatedGroups
  std::unique_ptr<InformationAtSolution> information_;
};

// The warnings for the groups whose residuals their noise does not explain
// (variance factor beyond kNoiseMismatch either way), or noise-free data.
void ReportNoiseMismatch(const NoiseConsistency& fit, NoiseModel model, RefineResult* r);

}  // namespace obslam::internal

#endif  // OBSLAM_SOLVER_SRC_NOISE_ESTIMATION_H_
