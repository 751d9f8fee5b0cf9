#ifndef OBSLAM_DIAGNOSTICS_PWCS_OBSERVABILITY_H_
#define OBSLAM_DIAGNOSTICS_PWCS_OBSERVABILITY_H_

// The paper's piecewise-constant-system (PWCS) analysis (its Sections 3-5).
//
// Segment j has constant specific force f_j over Delta_j, and the geometry is
// frozen at its start: r_cj = m_c - p(t_j), so the measurement of landmark c is
//   H_cj = [-I, 0, -/+[r_cj x]] (vehicle) and I (landmark c).
// Local observability matrix of segment j (eq. 4/15), over the vehicle and the
// landmarks seen in the segment:
//   Q_j = [H_j; H_j F_j; H_j F_j^2; ...; H_j F_j^K].
// F is nilpotent (F^3 = 0), so K = 2 gives the rank of K = n - 1 (eq. 4).
// Total observability matrix (eqs. 9-13) over (x0, dm_1..dm_L): the rows of
// Q_j, kept only for the landmarks seen in segment j (the indicators a_cj),
// times the transition from t0 to t_j,
//   Phi_{0->j} = e^{F_{j-1} Delta_{j-1}} ... e^{F_1 Delta_1},
// exact or first order (I + F Delta, the paper's Section 5).
//
// Expected (DESIGN.md, the paper): for two segments with f_1 x f_2 != 0 and
// two landmarks, TOM rank 12 of 15 for all four cases of Table 1 (null space:
// the three translations); case 2 segment 1 LOM rank 8 of 12. The frozen r
// is what makes yaw look observable here; see time_varying_observability.h.

#include <vector>

#include <Eigen/Core>

#include "obslam/core/ins_error_model.h"
#include "obslam/core/pwcs_model.h"
#include "obslam/diagnostics/tom_rows.h"

namespace obslam {

struct PwcsOptions {
  TransitionOrder transition = TransitionOrder::kExact;
  AttitudeSign sign = AttitudeSign::kConsistent;
  // Highest power K of F in the LOM; rows for K > 2 vanish (F^3 = 0).
  int max_power = 2;
};

// Q_j over (x, dm_c for c in segment j's seen list, in that order).
Eigen::MatrixXd PwcsLocalObservabilityMatrix(const PwcsModel& model, int segment,
                                             const PwcsOptions& options);

// Streams the rows of Q_j into `sink`, landmark c of the seen list as
// landmark c: H_cj F_j^k, with the identity of dm_c for k = 0 (the landmark
// block of H F^k vanishes for k >= 1). The same rows as
// PwcsLocalObservabilityMatrix, grouped by landmark instead of by power.
void AppendPwcsLomRows(const PwcsModel& model, int segment, const PwcsOptions& options, TomRows* sink);

// Streams the TOM rows into `sink`.
void AppendPwcsTomRows(const PwcsModel& model, const PwcsOptions& options, TomRows* sink);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_PWCS_OBSERVABILITY_H_
