#ifndef OBSLAM_DIAGNOSTICS_GAUGE_ANALYSIS_H_
#define OBSLAM_DIAGNOSTICS_GAUGE_ANALYSIS_H_

// The gauge analysis of a smoother problem as posed (`obslam gauge`): the null
// space of its stacked Jacobian, the match of that null space with the total
// observability matrices, and for every gauge freedom whether it is free or
// what fixes it.
//
// At the current estimate, over every tangent direction of every block that
// is not held constant (keyframe states, biases, landmarks; plus three empty
// columns per unobserved landmark of the map):
//   data   the Jacobian of the measurements (factor_kind.h's IsData: IMU, bias
//          random walk, observations of the estimated landmarks). Its null
//          space N is what the data leave free (jacobian_null_space.h: null
//          only across a gap of at least min_gap; weak directions apart).
//   posed  what the rest of the problem fixes of N: the factors beyond the
//          data (the first-state and bias priors, position fixes, surveyed
//          landmarks, landmark priors; their Jacobian J_F) and the directions
//          the fixed gauge holds (H). With N_h = N null(H N) (the held
//          directions removed exactly), the problem as posed is rank-deficient
//          exactly along N_h null(J_F N_h): the null space of the small matrix
//          J_F N_h, decided by its own singular values with the same rule
//          (null at or below relative_tolerance * its largest singular value,
//          across a gap of min_gap; weak below the tolerance without one),
//          and reported with them. No second iteration over the whole
//          Jacobian is needed.
// The gauge dictionary (gauge_directions.h) names both null spaces; every
// null or weak direction is named or described as unexplained, and the
// counts are those of the names. An entry g (translation_x/y/z, yaw, roll,
// pitch, velocity_x/y/z, landmark_<id>) of the table is
//   fixed         by "the data (observable)" when it is not in N; otherwise by
//                 the factors beyond the data that see its null direction n
//                 (J_F n != 0) and the held first position and yaw;
//   weakly_fixed  when the standard deviation those factors imply along it,
//                 1 / |J_fixers n| for n at the entry's physical scale (1 m,
//                 1 rad, 1 m/s), exceeds weak_translation_m / weak_rotation_rad,
//                 or when it lies in the posed problem's weak directions;
//   free          when it lies in the posed null space.
//
// With bias blocks, the tilt/accelerometer-bias pairs (gauge_directions.h)
// follow as roll_accel_bias and pitch_accel_bias, built over every block (the
// world tilted about the first position, the accelerometer biases moved by
// C^T (g_n x a)): free, fixed or weakly fixed as above when the data leave
// them free (constant attitude); otherwise fixed or, with a standard
// deviation from the data alone above weak_rotation_rad, weakly fixed, the
// data listed first in fixed_by with that standard deviation. Then the bias
// axes accel_bias_x..z, gyro_bias_x..z, each only when the data leave it
// free: the null direction n = N a whose first state and first bias block
// are (0, e_i) (gauge_directions.h's Membership over those 15 rows; the
// other blocks as N has them), free, fixed or weakly fixed (above
// weak_accel_bias_mps2 / weak_gyro_bias_rad_s) by the factors that see n.
// TOM match: the data null space restricted to (x_0, landmarks) against the
// null space of the time-varying TOM built at the same estimate and keyframe
// times (time_varying_observability.h, from the keyframe states; bearing rows
// for pixel tracks, whose dictionary has `scale` too): they agree
// when their dimensions are equal and the largest principal angle is under
// kSubspacesAgreeRad. Against the paper's PWCS TOM of the estimate (segments
// found in the specific force, pwcs_segmentation.h, or of pwcs_segment_s
// seconds when given) the directions in which they differ are named (yaw:
// the frozen geometry's spurious information). And the paper's linear
// error-state batch problem (solver/linear_error_state_problem.h) on the same
// segments: its Jacobian's null space against the PWCS TOM. (Neither for pixel
// tracks: the paper's PWCS model has relative-position rows only.)

#include <string>
#include <vector>

#include "obslam/core/scenario.h"
#include "obslam/core/status.h"
#include "obslam/diagnostics/gauge_directions.h"
#include "obslam/diagnostics/gauge_status.h"
#include "obslam/diagnostics/jacobian_null_space.h"
#include "obslam/diagnostics/observability_analysis.h"
#include "obslam/solver/smoother_problem.h"

namespace obslam {

struct GaugeOptions {
  NullSpaceOptions null_space;
  double angle_tolerance_rad = kGaugeAngleTolerance;
  double weak_translation_m = 1e3;
  double weak_rotation_rad = 1.0;
  double weak_velocity_mps = 1e2;
  double weak_scale = 0.1;  // relative (pixel tracks' scale entry)
  double weak_accel_bias_mps2 = 1.0;    // bias axis entries
  double weak_gyro_bias_rad_s = 0.1;
  bool compare_tom = true;
  bool compare_pwcs = true;
  bool linear_model = true;
  // PWCS segments: of this length [s] when positive, else found in the
  // specific force of the estimate (pwcs_segmentation.h).
  double pwcs_segment_s = 0.0;
  // Landmarks of the map that no factor sees (not surveyed): free by nature,
  // reported as such.
  std::vector<LandmarkSpec> unobserved_landmarks;
};

struct GaugeEntry {
  std::string name;
  GaugeStatus status = GaugeStatus::kFixed;
  std::vector<std::string> fixed_by;
  // Free dimensions in the data and as posed (landmark entries have 3).
  int dimension = 1;
  int free_in_data = 0;
  int free_as_posed = 0;
  // |J_F n| / |n| for its null direction n (the weakest axis for landmarks;
  // -1 where it does not apply: observable or held), and the standard
  // deviation the fixing factors imply along the physical direction [unit]
  // (0 when held, +inf when free, -1 when observable).
  double singular_value = -1.0;
  double std = 0.0;
  std::string unit;  // "m", "rad" or "m/s"
};

// A direction under the rank tolerance without a gap: named, with its
// singular value (of the column-scaled matrix for the data, of J_F N_h as
// posed) and the standard deviation its information implies along the unit
// direction (as posed).
struct WeakDirection {
  std::string name;
  double singular_value = 0.0;
  double std = 0.0;
};

// What the factors beyond the data fix of the data null space.
struct PosedNullSpace {
  int rows = 0;     // residuals of the factors beyond the data
  int columns = 0;  // of the problem
  int data_nullity = 0;
  int held = 0;     // held directions removed from the data null space
  // Of J_F N_h, ascending (one per remaining data null direction).
  Eigen::VectorXd singular_values;
  double tolerance = 0.0;
  double gap = 0.0;  // as JacobianNullSpace::gap
  Eigen::MatrixXd basis;  // orthonormal, data columns
  std::vector<WeakDirection> weak;
  Eigen::MatrixXd weak_basis;  // data columns x weak, orthonormal, in the order of `weak`
  int nullity() const { return static_cast<int>(basis.cols()); }
};

// A null space compared with a TOM's.
struct TomComparison {
  bool computed = false;
  std::string against;      // "time-varying TOM at the estimate", ...
  int jacobian_nullity = 0;  // of the restricted Jacobian null space
  int tom_nullity = 0;
  int tom_rank = 0;
  int tom_weak = 0;
  int tom_columns = 0;
  double tom_gap = 0.0;
  double max_principal_angle_rad = 0.0;  // the smaller subspace inside the larger
  // Equal dimensions and max_principal_angle_rad < kSubspacesAgreeRad.
  bool agree = false;
  // Or the dimensions differ only by directions resolved above the exact
  // ones (numerical_rank.h's SplitNullAbove) in the analysis with more null
  // directions: the smaller null space lies in the larger, and in that
  // analysis's spectrum (relative to sigma_1) a gap of at least the rank
  // rule's min_gap separates its `near_tolerance.count` largest null values
  // from the rest. Those directions are weakly observable at this estimate
  // and null by the rank tolerance only (a constant-attitude flight at its
  // solution: the tilt/accelerometer-bias pairs, seen through the estimate's
  // small attitude errors); the exact null spaces agree.
  bool agree_exact = false;
  struct NearTolerance {
    int count = 0;
    std::string in;  // "the Jacobian" or the TOM's name
    Eigen::VectorXd singular_values;  // relative to sigma_1, ascending
    double gap = 0.0;  // above the exact ones
  } near_tolerance;
  NullSpaceDescription jacobian_description, tom_description;
  std::vector<std::string> differences;  // "yaw: free in the Jacobian, observable in the PWCS TOM"
  std::string segments;  // PWCS: the segments used, described
  double seconds = 0.0;
  std::string skipped;  // why it was not computed though asked for
};

struct GaugeReport {
  std::string gauge_mode;        // the problem's GaugeMode
  std::string covariance_gauge;  // in which gauge its covariances are expressed
  int keyframes = 0;
  int landmarks = 0;             // estimated, with columns
  int unobserved_landmarks = 0;
  int bias_blocks = 0;           // with columns
  std::vector<std::string> held;
  JacobianNullSpace data;
  PosedNullSpace posed;
  NullSpaceDescription data_description, posed_description;
  std::vector<WeakDirection> data_weak;  // std unused (-1)
  double posed_seconds = 0.0;
  double min_gap = 0.0;  // of the rank rule
  std::vector<GaugeEntry> gauges;
  TomComparison time_varying, pwcs, linear_model;
  // With a constant bias block: the data null space restricted to (x_0, b,
  // landmarks) against the time-varying TOM with constant bias errors at the
  // estimate (time_varying_observability.h, one step between keyframes).
  TomComparison time_varying_biases;
  // What the estimate analysed leaves out or could not place: the solve's
  // warnings and, for pixel tracks, pixel_track_warnings.h's (dataset_gauges.h).
  std::vector<std::string> warnings;
  double seconds = 0.0;
};

StatusOr<GaugeReport> AnalyzeGauges(SmootherProblem* problem, const GaugeOptions& options = {});

// "gauge free: translation_x, translation_y, translation_z, yaw" or "gauge
// fixed by the first-state prior": one line for `obslam refine`, from the
// data Jacobian's action on the rigid motions of the gauge group only (cheap:
// no null space).
std::string GaugeSummaryLine(SmootherProblem* problem);

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_GAUGE_ANALYSIS_H_
