#ifndef OBSLAM_SOLVER_EKF_RUN_H_
#define OBSLAM_SOLVER_EKF_RUN_H_

// The EKF over a whole dataset (`obslam ekf`): the filter (error_state_ekf.h)
// started at the first IMU sample from dataset.yaml's initial estimate and
// prior, propagated through every IMU sample and updated at every camera
// epoch, with its estimate and vehicle covariance recorded after each epoch's
// update. The covariance simulation (kTruth) needs the dataset's ground truth
// (groundtruth.csv and landmarks.csv) and records the truth as its "estimate".
//
// Its evaluation against the ground truth is core/trajectory_evaluation.h's
// EvaluateAgainstTruth (report/truth_evaluation.h chooses its options). Its report as summary.json is report/estimator_summary.h's.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "obslam/core/dataset.h"
#include "obslam/core/status.h"
#include "obslam/core/trajectory_estimate.h"
#include "obslam/solver/error_state_ekf.h"
#include "obslam/solver/filter_divergence.h"

namespace obslam {

struct EkfResult {
  EkfOptions options;
  // Per camera epoch (after its update); landmarks by id, at the end or when
  // marginalised (landmark_window_s).
  TrajectoryEstimate estimate;
  int observations = 0;
  int updates = 0;
  int rejected = 0;
  int dropped = 0;  // outside the IMU log
  int skipped = 0;  // in epochs within min_update_interval_s of the last update
  int initialized = 0;
  // Pixel tracks (error_state_ekf.h): pixels that waited for their track's
  // triangulation; the tracks, and their pixels, that never entered the
  // state; the tracks tested at their initialisation and those that failed.
  int waiting = 0;
  int untriangulated_tracks = 0;
  int tracks_tested = 0;    // at their initialisation
  int tracks_rejected = 0;  // by its gate
  int untriangulated_pixels = 0;
  int measurement_dim = 3;  // degrees of freedom of one observation's NIS
  // Set when the start was aligned (ekf_options.h's StartAlignment).
  struct Alignment {
    double window_s = 0.0;  // from the first IMU sample to the window's last epoch
    int observations = 0;       // in the window and in the start: not updates
    double tilt_sigma_deg = 0.0;  // of the aligned start, largest of roll and pitch
    // Pixel tracks of the window that are not in the start: those the
    // alignment left out as mismatches, those that do not triangulate in the
    // window (one view, or too little parallax in it), and the window's
    // pixels of them, which are in neither the start nor an update.
    int mismatched_tracks = 0;
    int untriangulated_tracks = 0;
    int left_out = 0;
  };
  std::optional<Alignment> alignment;
  double nis_sum = 0.0;
  double gate = 0.0;
  double propagation_s = 0.0;
  double update_s = 0.0;
  double wall_time_s = 0.0;
  // What the user must hear even with --quiet: observations left out, most
  // of them rejected (the filter lost).
  std::vector<std::string> warnings;
  // Set when the filter was judged lost (filter_divergence.h); the run
  // goes on to the end and its outputs are written: a lost filter is a
  // benchmark result. An estimate or vehicle covariance that stops being
  // finite is lost too, and ends the run at the epoch before (an error if
  // that is the first).
  std::optional<LostFilter> lost;

  std::string EstimatorName() const;
};

// Called after every epoch's update, for quantities beyond the recorded ones
// (cross-covariances, relative positions).
using EkfObserver = std::function<void(const ErrorStateEkf&)>;

StatusOr<EkfResult> RunEkf(const Dataset& dataset, const EkfOptions& options, const EkfObserver& observer = {});

}  // namespace obslam

#endif  // OBSLAM_SOLVER_EKF_RUN_H_
