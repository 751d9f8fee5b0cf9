#ifndef OBSLAM_DIAGNOSTICS_PROBLEM_GAUGES_H_
#define OBSLAM_DIAGNOSTICS_PROBLEM_GAUGES_H_

// Gauge analysis of anyone's ceres::Problem (not only obslam's
// SmootherProblem): which motions of the whole world the problem leaves free,
// which it fixes and what fixes them.
//
// The user tags the parameter blocks that live in the world frame by role
// (ProblemGaugeSpec): points (body positions, landmarks), velocities,
// attitudes with their storage and direction, and poses stored world-to-body.
// From the tags the world motions are generated as candidate directions, each
// the derivative d x / d alpha at alpha = 0 of every block's own parameters
// for a unit amount alpha of the motion (in a world frame whose z axis is
// vertical, as in ENU or NED):
//   translation_x/y/z   p_w -> p_w + alpha e              [m]
//   roll, pitch, yaw    p_w -> Exp(alpha e) p_w, e = world x, y, z through
//                       the origin                       [rad]
//   scale               p_w -> (1 + alpha) p_w           [1] (relative)
// under which a point moves as p_w, a velocity as v_w (not by translations),
// an attitude R_wb -> Exp(alpha e) R_wb (R_bw -> R_bw Exp(-alpha e)), and a
// world-to-body translation t_bw (p_b = R_bw p_w + t_bw) as -R_bw e, 0 and
// t_bw. Untagged blocks (biases, intrinsics) do not move. Users add their own
// candidates (CandidateDirection) in the same form, e.g. for parameterisations
// the roles do not cover.
//
// The analysis, at the current parameter values: the Jacobian J of every
// residual (Problem::Evaluate, robust losses applied, tangent coordinates of
// each block's manifold) over the blocks the problem does not hold constant;
// its null space N with the rank rule of jacobian_null_space.h (null only
// across a gap of min_gap; directions under the tolerance without a gap are
// weak and reported apart, with a warning). A candidate's ambient derivative d
// of a block is taken into its tangent by the manifold's MinusJacobian,
// g = M(x) d; the manifold holds part of the candidate when PlusJacobian g
// does not give d back (a SubsetManifold, say). For each candidate g (over the
// variable columns):
//   free          when the principal angle between g and N is under
//                 angle_tolerance_rad;
//   weakly_fixed  when it lies in span(N, weak directions) instead, or when
//                 the standard deviation the problem implies along it,
//                 1 / |J g| (the information along g alone, other directions
//                 held: a lower bound of the marginal one), exceeds the
//                 weak limit of its unit;
//   fixed         otherwise.
// fixed_by names the residual groups whose Jacobian in the blocks' own
// coordinates, over every block (constant ones too), sees the whole motion
// (|J_group d| above 1e-9 |J_group| |d|), the constant blocks the motion
// moves and the blocks whose manifold holds part of it. A candidate that
// moves no variable block is held (std 0).
// The free candidates' span is compared with N by principal angles; the null
// directions beyond it are "unexplained": each described as a combination of
// the candidates when it lies in their span (a rotation about a point other
// than the origin: yaw plus translations), else by its largest components.

#include <map>
#include <string>
#include <vector>

#include <ceres/problem.h>
#include <Eigen/Core>

#include "obslam/core/status.h"
#include "obslam/diagnostics/gauge_directions.h"
#include "obslam/diagnostics/gauge_status.h"
#include "obslam/diagnostics/jacobian_null_space.h"

namespace obslam {

// How an attitude block stores its rotation: a unit quaternion in Ceres' order
// (w, x, y, z; ceres::QuaternionManifold), in Eigen's (x, y, z, w;
// ceres::EigenQuaternionManifold), or a rotation vector (ceres' angle-axis).
enum class RotationStorage { kQuaternionWxyz, kQuaternionXyzw, kAngleAxis };
// Which rotation a block holds: R_wb maps body vectors into the world frame,
// R_bw = R_wb^T maps world vectors into the body frame.
enum class RotationDirection { kBodyToWorld, kWorldToBody };

// A direction of the whole problem: for each block it moves, the derivative of
// that block's parameters (ambient, as stored) for a unit amount of it.
struct CandidateDirection {
  std::string name;
  std::string unit;  // of the amount: "m", "rad", "1"
  std::map<const double*, Eigen::VectorXd> derivative;
};

// The roles of a problem's blocks, its residual groups and extra candidates.
class ProblemGaugeSpec {
 public:
  // A point in the world frame [m]: a body position or a landmark.
  ProblemGaugeSpec& AddPoint(double* p_w, std::string name);
  // A velocity in the world frame [m/s].
  ProblemGaugeSpec& AddVelocity(double* v_w, std::string name);
  ProblemGaugeSpec& AddAttitude(double* rotation, RotationStorage storage, RotationDirection direction,
                                std::string name);
  // A world-to-body pose (R_bw, t_bw) with p_b = R_bw p_w + t_bw, as in bundle
  // adjustment; the rotation block is tagged as well.
  ProblemGaugeSpec& AddWorldToBodyPose(double* rotation, double* t_bw, RotationStorage storage, std::string name);
  // A named group of residual blocks (e.g. "relative pose", "prior"); blocks
  // in no group form "other residuals".
  ProblemGaugeSpec& AddResidualGroup(std::string name, std::vector<ceres::ResidualBlockId> blocks);
  ProblemGaugeSpec& AddCandidate(CandidateDirection candidate);
  // Whether the world motions above are generated (default on).
  ProblemGaugeSpec& WorldMotions(bool on);
  // Names for blocks without a role (e.g. "bias_3"), used in descriptions.
  ProblemGaugeSpec& Name(const double* block, std::string name);

  enum class Role { kPoint, kVelocity, kAttitude, kWorldToBodyTranslation };
  struct Tagged {
    double* values = nullptr;
    Role role = Role::kPoint;
    std::string name;
    RotationStorage storage = RotationStorage::kQuaternionWxyz;
    RotationDirection direction = RotationDirection::kBodyToWorld;
    const double* rotation = nullptr;  // kWorldToBodyTranslation: its R_bw block
  };
  struct Group {
    std::string name;
    std::vector<ceres::ResidualBlockId> blocks;
  };
  const std::vector<Tagged>& tagged() const { return tagged_; }
  const std::vector<Group>& groups() const { return groups_; }
  const std::vector<CandidateDirection>& candidates() const { return candidates_; }
  const std::map<const double*, std::string>& names() const { return names_; }
  bool world_motions() const { return world_motions_; }

 private:
  std::vector<Tagged> tagged_;
  std::vector<Group> groups_;
  std::vector<CandidateDirection> candidates_;
  std::map<const double*, std::string> names_;
  bool world_motions_ = true;
};

struct ProblemGaugeOptions {
  NullSpaceOptions null_space;
  double angle_tolerance_rad = kGaugeAngleTolerance;
  // Weak limits of the implied standard deviation, by unit.
  double weak_translation_m = 1e3;
  double weak_rotation_rad = 1.0;
  double weak_scale = 1.0;
  double weak_other = 1e3;
};

struct ProblemGaugeEntry {
  std::string name;
  std::string unit;
  GaugeStatus status = GaugeStatus::kFixed;
  std::vector<std::string> fixed_by;
  double angle_to_null_space_rad = 0.0;  // pi/2 when the candidate moves no variable block
  // 1 / |J g| along the candidate [unit]: +inf when free, 0 when held.
  double std = 0.0;
};

struct ProblemGaugeReport {
  int rows = 0;
  int columns = 0;
  int parameter_blocks = 0;  // variable
  int constant_blocks = 0;
  JacobianNullSpace null_space;
  std::vector<ProblemGaugeEntry> gauges;
  // Largest principal angle between the span of the free candidates and N
  // (the smaller inside the larger; 0 when either is empty).
  double max_principal_angle_rad = 0.0;
  // Null directions beyond the free candidates, each by its largest
  // components ("+0.71 pose_2[0] -0.71 landmark_4[1]").
  std::vector<std::string> unexplained;
  // Weak directions, described the same way.
  std::vector<std::string> weak;
  std::vector<std::string> warnings;
  double seconds = 0.0;

  // A table: one line per candidate, then the null space's summary.
  std::string Text() const;
};

// Errors: a tagged or named block or a grouped residual block that the
// problem does not have, a block of the wrong size for its role or with two
// roles, a residual
// block in two groups, a candidate whose derivative has the wrong size, or an
// empty problem.
StatusOr<ProblemGaugeReport> AnalyzeProblemGauges(ceres::Problem* problem, const ProblemGaugeSpec& spec,
                                                  const ProblemGaugeOptions& options = {});

}  // namespace obslam

#endif  // OBSLAM_DIAGNOSTICS_PROBLEM_GAUGES_H_
