#ifndef OBSLAM_DIAGNOSTICS_GAUGE_DIRECTIONS_H_
#define OBSLAM_DIAGNOSTICS_GAUGE_DIRECTIONS_H_

// Named directions of inertial SLAM (the gauge dictionary), and null spaces
// described in them.
//
// A vehicle entry is named by the error of the first state it carries,
// x0 = (dp, dv, psi) of ins_error_model.h for a unit physical change:
//   translation_x/y/z   dp = e                       (1 m)
//   yaw, roll, pitch    dp = a x p, dv = a x v, psi = -a   (a rotation by 1 rad
//                       about up, nav x, nav y through the origin; psi = -a
//                       because C = Exp(-psi) C_hat)
//   velocity_x/y/z      dv = e                       (1 m/s)
// With bias errors in the state (StateLayout::biases), x0 = (dp, dv, psi,
// db_a, db_g) of ins_bias_error_model.h: the entries above have no bias part,
// and BiasDirections adds
//   roll_accel_bias,    the world tilted by 1 rad about nav x (nav y), as
//   pitch_accel_bias    roll (pitch) above, with the constant accelerometer
//                       bias that hides the tilted gravity from the IMU:
//                       db_a = C0^T (g_n x a), C0 the first attitude, so
//                       for a level start with g_n = (0, 0, -g):
//                       roll_accel_bias: psi_x = -1, db_a = C0^T (0, -g, 0);
//                       pitch_accel_bias: psi_y = -1, db_a = C0^T (g, 0, 0).
//                       (Rotating the world by a turns the true specific
//                       force in the body to f_b - C^T (g_n x a): a constant
//                       bias change cancels it exactly while C stays C0, so
//                       these are null directions of flights at constant
//                       attitude, and observable once the attitude changes.)
//   accel_bias_x/y/z    db_a = e                     (1 m/s^2)
//   gyro_bias_x/y/z     db_g = e                     (1 rad/s)
// For a camera that measures bearings only (pixel tracks), ScaleDirection adds
//   scale               the world scaled by 1 + 1 about the first camera
//                       centre c_0 = p_0 + C_0 r_bc: dp_k = p_k - p_0,
//                       dv_k = v_k, psi = 0, dm = m - c_0, so x0 = (0, v_0, 0)
//                       (unit "1": a relative change). The bearings are
//                       unchanged while the attitude is constant; the IMU
//                       readings while the velocity is (no acceleration): a
//                       null direction of a monocular flight at constant
//                       velocity and attitude, observable from the
//                       accelerometer once the vehicle accelerates, and
//                       always from a stereo baseline. It shares x0 with the
//                       velocity entries along v_0 and comes before them: a
//                       direction is named once, by the first entry that
//                       holds it.
// A null space N (of a TOM or a stacked Jacobian, orthonormal columns) holds
// such an entry when x0 lies in the span of N's first-state rows N_0: some
// null direction changes the first state exactly that way, the rest of the
// problem following as the measurements require. That null direction,
// n = N a with N_0 a = x0 (minimum-norm a), is what the entry names: for the
// translations and yaw it is the rigid motion of the whole world
// (yaw_translation.h), the gauge of inertial SLAM; roll and pitch are in a
// null space only where gravity does not fix the tilt (no landmark seen
// twice, say), velocity where nothing fixes the initial velocity. A landmark
// entry (landmark_<id>) is the landmark's own three axes, free only when
// nothing observes it.
//
// Description: the entries wholly in N, then the rest of N ("unexplained",
// each remainder direction by its largest components). Every null direction
// is counted once: the dimensions of the named entries plus the unexplained
// ones sum to the nullity.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/diagnostics/state_layout.h"

namespace obslam {

struct GaugeDirection {
  std::string name;  // translation_x, ..., velocity_z, roll_accel_bias, ..., landmark_<id>
  Eigen::VectorXd x0;  // vehicle entries: 9 coordinates, or 15 with biases
  std::string unit;  // of the unit change: "m", "rad", "m/s", "m/s^2", "rad/s"
  int landmark = -1;  // landmark entries: the landmark's index,
  int offset = -1;    // and the first column of its dm.
  // Reported in gauge tables even when observable (translations, yaw, roll,
  // pitch, the tilt/bias pairs); velocity, bias and landmark entries only
  // when free.
  bool always_reported = false;

  bool is_landmark() const { return landmark >= 0; }
  int dimension() const { return is_landmark() ? 3 : 1; }
};

// The dictionary: the nine vehicle entries at the first state (with `scale`,
// ScaleDirection after pitch), then one entry per landmark of the layout.
std::vector<GaugeDirection> GaugeDictionary(const StateLayout& layout, const NavState& first_state,
                                            bool scale = false);

// The scale entry at the first state (vehicle_dim coordinates), or nothing
// when the first velocity is below kScaleMinSpeed (x0 would vanish).
constexpr double kScaleMinSpeed = 1e-3;  // [m/s]
std::optional<GaugeDirection> ScaleDirection(const NavState& first_state, int vehicle_dim);

// The entries of a state with bias errors, for gravity vector g_n: the two
// tilt/bias pairs and the six bias axes (15 coordinates).
std::vector<GaugeDirection> BiasDirections(const NavState& first_state, const Eigen::Vector3d& g_n);

// Columns of a null space: where the first state's 9 coordinates are, and
// how to name any column.
struct NullSpaceColumns {
  std::vector<int> first_state;  // 9 columns (dp, dv, psi), 15 with the biases
  ColumnNamer name;
  static NullSpaceColumns Of(const StateLayout& layout);
};

// Where a dictionary entry lies relative to a null space N.
struct GaugeMembership {
  int free_dimensions = 0;     // how many of its dimensions lie in N
  double max_angle_rad = 0.0;  // largest principal angle of the entry to N (first-state rows for vehicle entries)
  // The null directions that carry it (columns x free_dimensions): n = N a at
  // the entry's physical scale for vehicle entries, unit axes for landmarks.
  Eigen::MatrixXd directions;
  bool unobservable(const GaugeDirection& g) const { return free_dimensions == g.dimension(); }
};
// Whether every column of `directions` lies in the span of `span`'s columns to
// the angle tolerance (an entry's directions already named by another).
bool WithinSpan(const Eigen::MatrixXd& directions, const Eigen::MatrixXd& span, double angle_tolerance_rad);

// The null space is N = [null_space, e_j for j in null_axes] (numerical_rank.h's
// RankResult; null_axes ascending, null_space zero in their rows; empty when
// null_space is the whole basis).
GaugeMembership Membership(const GaugeDirection& gauge, const Eigen::MatrixXd& null_space,
                           const std::vector<int>& null_axes, const NullSpaceColumns& columns,
                           double angle_tolerance_rad);

struct NullSpaceDescription {
  std::vector<std::string> gauges;        // dictionary entries wholly in N
  std::vector<int> gauge_dimensions;      // their dimensions
  std::vector<bool> gauge_is_landmark;    // whether each is a landmark's entry (or its depth)
  std::vector<std::string> unexplained;   // DescribeDirection of each remainder direction
  // Named dimensions plus unexplained directions: the nullity.
  int count() const;
  // "translation_x, landmark_4 (3 axes), unexplained [dv_x + 0.2 psi_y]"; above
  // six whole landmarks (or six depths), those are counted with three names:
  // "translation_x, 1607 whole landmarks, 3 axes each (landmark_16, ...)".
  std::string Text() const;
};
NullSpaceDescription DescribeNullSpace(const std::vector<GaugeDirection>& dictionary,
                                       const Eigen::MatrixXd& null_space, const std::vector<int>& null_axes,
                                       const NullSpaceColumns& columns, double angle_tolerance_rad);

inline constexpr double kGaugeAngleTolerance = 1e-6;  // [rad]

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_GAUGE_DIRECTIONS_H_
