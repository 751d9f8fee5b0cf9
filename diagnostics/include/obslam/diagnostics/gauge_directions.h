#ifndef OBSLAM_DIAGNOSTICS_GAUGE_DIRECTIONS_H_
#define OBSLAM_DIAGNOSTICS_GAUGE_DIRECTIONS_H_

// Physical gauge directions of inertial SLAM, at a linearisation point, in the
// error-state coordinates of state_layout.h, and the null space expressed in
// them.
//
// A global motion of the world changes every state consistently:
//   translation along e:            dp_k = e,       dv_k = 0,       psi_k = 0,  dm_l = e
//   rotation by a about axis a      dp_k = a x p_k, dv_k = a x v_k, psi_k = -a, dm_l = a x m_l
//   through the origin:
// (psi = -a because C = Exp(-psi) C_hat and the rotated attitude is Exp(a) C).
// The dictionary holds translation_x/y/z, yaw (a = up), roll (a = east, nav
// x), pitch (a = north, nav y), and for each landmark its own three axes
// (landmark_<id>). Of these only the translations and yaw leave the IMU
// readings and the relative observations unchanged; with gravity known roll
// and pitch are observable, and a landmark is free only when nothing observes it.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/nav_state.h"
#include "obslam/diagnostics/state_layout.h"

namespace obslam {

struct GaugeDirection {
  std::string name;       // translation_x, ..., pitch, landmark_<id>
  Eigen::MatrixXd basis;  // columns x 1, unit; empty for landmark entries.
  // Norm of the physical direction (a 1 m translation, a 1 rad rotation)
  // that `basis` normalises; 1 for landmark entries (1 m along each axis).
  double physical_norm = 1.0;
  int landmark = -1;      // landmark index for per-landmark entries,
  int offset = -1;        // and the first column of its dm.

  int dimension() const { return landmark >= 0 ? 3 : static_cast<int>(basis.cols()); }
  // The orthonormal basis (columns x dimension); landmark entries are built
  // on demand so that a large map's dictionary stays O(L) in memory.
  Eigen::MatrixXd Basis(int columns) const;
};

// states: the K vehicle states of the layout; landmarks_n: the L landmarks.
std::vector<GaugeDirection> GaugeDictionary(const StateLayout& layout,
                                            const std::vector<NavState>& states,
                                            const std::vector<Eigen::Vector3d>& landmarks_n);

// Where a gauge direction lies relative to a null space N (orthonormal).
struct GaugeMembership {
  int free_dimensions = 0;  // how many of its basis dimensions lie in N.
  double max_angle_rad = 0.0;  // largest principal angle of span(basis) to N.
  bool unobservable(const GaugeDirection& g) const { return free_dimensions == g.dimension(); }
};
GaugeMembership Membership(const GaugeDirection& gauge, const Eigen::MatrixXd& null_space,
                           double angle_tolerance_rad);

// The null space named: which dictionary directions it contains, and
// descriptions of what is left over (unexplained directions).
struct NullSpaceDescription {
  std::vector<std::string> gauges;       // fully free dictionary entries.
  std::vector<std::string> unexplained;  // DescribeDirection of the remainder.
};
NullSpaceDescription DescribeNullSpace(const StateLayout& layout,
                                       const std::vector<GaugeDirection>& dictionary,
                                       const Eigen::MatrixXd& null_space,
                                       double angle_tolerance_rad);
// The same for any column layout, named by `column_name`.
NullSpaceDescription DescribeNullSpace(const ColumnNamer& column_name,
                                       const std::vector<GaugeDirection>& dictionary,
                                       const Eigen::MatrixXd& null_space,
                                       double angle_tolerance_rad);

inline constexpr double kGaugeAngleTolerance = 1e-6;  // [rad]

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_GAUGE_DIRECTIONS_H_
