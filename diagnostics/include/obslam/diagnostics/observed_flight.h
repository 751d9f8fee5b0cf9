#ifndef OBSLAM_DIAGNOSTICS_OBSERVED_FLIGHT_H_
#define OBSLAM_DIAGNOSTICS_OBSERVED_FLIGHT_H_

// Flights as the observability analyses see them (observability_analysis.h's
// ObservedFlight): a scenario's, and a dataset folder's, so that a recorded
// log gets the PWCS and time-varying analyses, not only scenario files.
//
// A scenario: its true trajectory sampled at the first time and at every
// camera epoch of its schedule (pinhole cameras: every landmark in view of
// each camera, a bearing each — a frontend that tracks everything it sees); its own segments for the PWCS model, or those
// found in the trajectory's specific force (at the IMU rate, with its
// accelerometer noise) when it is a pose file.
//
// A dataset. The states: the ground truth at the first IMU sample and at every camera
// epoch when it covers them all and landmarks.csv gives every observed
// landmark; otherwise the smoother's estimate (refine, solver/refine.h) at its
// keyframes, and its landmarks. The schedule: which landmarks each camera
// epoch observes (observations.csv; pixel tracks: tracks.csv, a bearing per
// pixel with its camera's centre, and the tracks as the landmarks). Landmarks of landmarks.csv that nothing
// observes enter as never seen. The PWCS segments: the change points of the
// nav-frame specific force of the IMU log along those states
// (pwcs_segmentation.h, with the accelerometer noise of dataset.yaml), or
// segments of segment_s seconds when it is positive.

#include <functional>
#include <string>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/solver/smoother_options.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

struct DatasetFlightOptions {
  SmootherOptions smoother;   // for the estimate when the truth cannot serve
  double segment_s = 0.0;     // PWCS segments of this length [s]; 0: found
};

StatusOr<ObservedFlight> ObservedFlightOfDataset(const Dataset& dataset, const std::string& name,
                                                 const DatasetFlightOptions& options);

StatusOr<ObservedFlight> ObservedFlightOfScenario(const Scenario& scenario);

// The keyframes of a smoother problem that observe something, as TOM epochs
// at its current states: what each sees, as index(l) of the problem's
// landmark l (left out when negative; ascending and once each for relative
// observations), and for pixel tracks one entry per pixel with the centre of
// its camera (bearing rows). The frames between keyframes that see something
// are epochs too, at the states the IMU carries them to (SmootherProblem::
// EpochState); epochs ascend in time.
std::vector<StateEpoch> ProblemEpochs(const SmootherProblem& p, const std::function<int(int)>& index);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_OBSERVED_FLIGHT_H_
