#ifndef OBSLAM_DIAGNOSTICS_STATE_LAYOUT_H_
#define OBSLAM_DIAGNOSTICS_STATE_LAYOUT_H_

// Column layout of an error state with K vehicle states and L landmarks:
//   (x_0, ..., x_{K-1}, dm_1, ..., dm_L),  x_k = (dp, dv, psi) (ins_error_model.h),
// or with `biases` x_k = (dp, dv, psi, db_a, db_g) (ins_bias_error_model.h),
// with names for reports: "dp_x", "psi_z", "dba_y", "dbg_z", "dm2_y"
// (landmark by id); with several vehicle states the vehicle names carry the
// index ("x3.dv_y"). A TOM or LOM has K = 1.

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace obslam {

struct StateLayout {
  int vehicle_states = 1;
  std::vector<int> landmark_ids;
  bool biases = false;

  int vehicle_dim() const { return biases ? 15 : 9; }
  int columns() const { return vehicle_dim() * vehicle_states + 3 * num_landmarks(); }
  int num_landmarks() const { return static_cast<int>(landmark_ids.size()); }
  int VehicleOffset(int k) const { return vehicle_dim() * k; }
  int LandmarkOffset(int l) const { return vehicle_dim() * vehicle_states + 3 * l; }

  // "dp", "dv", "psi", "dba", "dbg" (k = 0 for a single state) or "x3.dp".
  std::string VehicleBlockName(int k, int block) const;  // block: 0 dp, 1 dv, 2 psi, 3 dba, 4 dbg
  std::string LandmarkName(int l) const { return "dm" + std::to_string(landmark_ids[l]); }
  std::string ColumnName(int column) const;
};

// "c1 name1 + c2 name2 - ..." with coefficients at 3 significant digits and
// unit coefficients omitted, e.g. "dv_x - 0.1 psi_z".
std::string FormatCombination(const std::vector<std::string>& names,
                              const std::vector<double>& coefficients);

// The largest components of v (at most max_terms, those above 1e-3 of the
// largest), scaled so the largest is +1: a readable name of a raw direction.
std::string DescribeDirection(const StateLayout& layout, const Eigen::VectorXd& v,
                              int max_terms = 6);
using ColumnNamer = std::function<std::string(int)>;
std::string DescribeDirection(const ColumnNamer& column_name, const Eigen::VectorXd& v, int max_terms = 6);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_STATE_LAYOUT_H_
