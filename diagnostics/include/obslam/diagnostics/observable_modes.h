#ifndef OBSLAM_DIAGNOSTICS_OBSERVABLE_MODES_H_
#define OBSLAM_DIAGNOSTICS_OBSERVABLE_MODES_H_

// Names for the observable subspace of a TOM or LOM (one vehicle state).
//
// A linear functional c^T dx is observable iff c is orthogonal to the null
// space N. Named functionals are tried in order and kept when observable and
// independent of those already kept, until their span reaches the rank:
//   1. whole blocks: dp, dv, psi (dba, dbg with bias errors), dm_l;
//   2. relative positions: dp - dm_ref, dm_l - dm_ref (ref = the last landmark
//      that is observed), as in the paper's "dp - dm2, dm1 - dm2"; then dp - dm_l;
//   3. single components of those (dv_z, psi_x, (dp - dm2)_z, ...);
//   4. a component completed by one vehicle component, c + alpha e, with alpha
//      making it orthogonal to N (e.g. "dv_x - 0.1 psi_z" when yaw is free).
// Whatever rank remains is counted as unnamed combinations. Above 40
// landmarks the per-landmark candidates are left out of levels 1-4 and the
// observable differences dm_l - dm_ref are counted as one family (their
// dimensions are independent by construction), keeping the cost linear in L.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/diagnostics/state_layout.h"

namespace obslam {

struct ObservableModes {
  std::vector<std::string> named;
  int named_dimension = 0;
  int unnamed_dimension = 0;
};

// The null space is [null_space, e_j for j in null_axes] (RankResult's).
ObservableModes NameObservableModes(const StateLayout& layout, const Eigen::MatrixXd& null_space,
                                    const std::vector<int>& null_axes, int rank);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_OBSERVABLE_MODES_H_
