#ifndef OBSLAM_REPORT_TRUTH_EVALUATION_H_
#define OBSLAM_REPORT_TRUTH_EVALUATION_H_

// The estimators' results against the dataset's ground truth
// (core/trajectory_evaluation.h's EvaluateAgainstTruth), evaluated the way
// their reports state: the smoother's aligned by position and yaw when its
// gauge is free (the 4-DoF gauge of inertial SLAM, fixed otherwise), the EKF's
// as it is. The covariance simulation (EkfVariant::kTruth) records the truth
// as its estimate: nothing to evaluate.

#include "obslam/core/dataset.h"
#include "obslam/core/trajectory_evaluation.h"
#include "obslam/solver/ekf_run.h"
#include "obslam/solver/refine.h"

namespace obslam {

TruthEvaluation EvaluateAgainstTruth(const Dataset& dataset, const RefineResult& result);
TruthEvaluation EvaluateAgainstTruth(const Dataset& dataset, const EkfResult& result);

}  // namespace obslam

#endif  // OBSLAM_REPORT_TRUTH_EVALUATION_H_
