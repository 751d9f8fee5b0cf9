#ifndef OBSLAM_DIAGNOSTICS_SRC_GAUGE_TOM_COMPARISON_H_
#define OBSLAM_DIAGNOSTICS_SRC_GAUGE_TOM_COMPARISON_H_

// The comparisons of the gauge analysis (gauge_analysis.h): the data null
// space of a smoother problem, restricted to (x_0, landmarks), against the
// time-varying TOM and the paper's PWCS TOM built at the same estimate, and the
// paper's linear error-state batch problem against the PWCS TOM.

#include <Eigen/Core>

#include "gauge_coordinates.h"
#include "obslam/core/status.h"
#include "obslam/diagnostics/gauge_analysis.h"

namespace obslam::internal {

// Fills report->time_varying, pwcs and linear_model as options ask, from the
// data null space N (data columns).
Status CompareWithToms(SmootherProblem* p, const GaugeCoordinates& c, const Eigen::MatrixXd& N,
                       const GaugeOptions& options, GaugeReport* report);

}  // namespace obslam::internal

#endif  // OBSLAM_DIAGNOSTICS_SRC_GAUGE_TOM_COMPARISON_H_
