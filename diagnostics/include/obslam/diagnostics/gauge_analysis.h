#ifndef OBSLAM_DIAGNOSTICS_GAUGE_ANALYSIS_H_
#define OBSLAM_DIAGNOSTICS_GAUGE_ANALYSIS_H_

// The gauge analysis of a smoother problem as posed (`obslam gauge`): the null
// space of its stacked Jacobian, the match of that null space with the total
// observability matrices, and for every gauge freedom whether it is free or
// what fixes it.
//
// Two Jacobians at the current estimate, both over every tangent direction of
// every block that is not held constant (keyframe states, biases, landmarks;
// plus three empty columns per unobserved landmark of the map):
//   data   the measurements only (IMU, bias random walk, observations of the
//          estimated landmarks): its null space is what the data leave free;
//   posed  every factor of the problem, without the directions it holds
//          (the fixed gauge's first position and yaw).
// The gauge dictionary (gauge_directions.h) names both null spaces. A gauge g
// (translation_x/y/z, yaw, roll, pitch, landmark_<id>) is
//   fixed         by "the data (observable)" when it is not in the data's null
//                 space; otherwise by the factors beyond the data that see it
//                 (J_F g != 0, computed exactly, not through a rank decision):
//                 the held first position and yaw, the first-state prior, the
//                 position fixes, the surveyed landmarks, the landmark priors;
//   weakly_fixed  when the standard deviation those factors imply along the
//                 physical direction (1 m, 1 rad), 1 / |J_fixers g|, exceeds
//                 weak_translation_m or weak_rotation_rad (e.g. only the
//                 paper's 1e9 m^2 landmark prior holds it);
//   free          when it is in the data's null space and nothing else sees it.
// The posed Jacobian's null space is reported too: it counts as free every
// direction whose singular value is under the rank tolerance, so a gauge held
// only by a very weak prior may be weakly_fixed in the table and yet lie in
// that null space (free_as_posed says so).
//
// TOM match: the data null space restricted to (x_0, landmarks) against the
// null space of the time-varying TOM built at the same estimate and keyframe
// times (time_varying_observability.h, from the keyframe states): equal
// dimension and largest principal angle ~ 0. Against the paper's PWCS TOM of
// the estimate (segments of pwcs_segment_s seconds, pwcs_model.h) the
// directions in which they differ are named (yaw: the frozen geometry's
// spurious information). And the paper's linear error-state batch problem
// (solver/linear_error_state_problem.h) on the same segments: its Jacobian's
// null space against the PWCS TOM.

#include <string>
#include <vector>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/diagnostics/gauge_directions.h"
#include "obslam/diagnostics/jacobian_null_space.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

struct GaugeOptions {
  NullSpaceOptions null_space;
  double angle_tolerance_rad = kGaugeAngleTolerance;
  double weak_translation_m = 1e3;
  double weak_rotation_rad = 1.0;
  bool compare_tom = true;
  bool compare_pwcs = true;
  bool linear_model = true;
  double pwcs_segment_s = 50.0;
  // Landmarks of the map that no factor sees (not surveyed): free by nature,
  // reported as such.
  std::vector<LandmarkSpec> unobserved_landmarks;
};

enum class GaugeStatus { kFree, kFixed, kWeaklyFixed };
std::string ToString(GaugeStatus status);

struct GaugeEntry {
  std::string name;
  GaugeStatus status = GaugeStatus::kFixed;
  std::vector<std::string> fixed_by;
  // Free dimensions in the data and as posed (landmark entries have 3).
  int dimension = 1;
  int free_in_data = 0;
  int free_as_posed = 0;
  // |J_posed g| for the unit direction g (0 when free; absent, -1, when a held
  // direction fixes it), and the standard deviation the fixing factors imply
  // along the physical direction [m or rad] (0 when held, +inf when free).
  double singular_value = -1.0;
  double std = 0.0;
  std::string unit;  // "m" or "rad"
};

// A null space compared with a TOM's.
struct TomComparison {
  bool computed = false;
  std::string against;      // "time-varying TOM at the estimate", ...
  int jacobian_nullity = 0;  // of the restricted Jacobian null space
  int tom_nullity = 0;
  int tom_rank = 0;
  int tom_columns = 0;
  double max_principal_angle_rad = 0.0;  // the smaller subspace inside the larger
  std::vector<std::string> jacobian_gauges, tom_gauges;  // dictionary names of each
  std::vector<std::string> differences;  // "yaw: free in the Jacobian, observable in the PWCS TOM"
  double seconds = 0.0;
};

struct GaugeReport {
  std::string gauge_mode;        // the problem's GaugeMode
  std::string covariance_gauge;  // in which gauge its covariances are expressed
  int keyframes = 0;
  int landmarks = 0;             // estimated, with columns
  int unobserved_landmarks = 0;
  int bias_blocks = 0;           // with columns
  std::vector<std::string> held;
  JacobianNullSpace data, posed;
  NullSpaceDescription data_description, posed_description;
  std::vector<GaugeEntry> gauges;
  TomComparison time_varying, pwcs, linear_model;
  double seconds = 0.0;
};

StatusOr<GaugeReport> AnalyzeGauges(SmootherProblem* problem, const GaugeOptions& options = {});

// "gauge free: translation_x, translation_y, translation_z, yaw" or "gauge
// fixed by the first-state prior": one line for `obslam refine`, from the
// data Jacobian's action on the six global gauge directions only (cheap: no
// null space).
std::string GaugeSummaryLine(SmootherProblem* problem);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_GAUGE_ANALYSIS_H_
