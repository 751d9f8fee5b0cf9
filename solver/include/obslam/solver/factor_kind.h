#ifndef OBSLAM_SOLVER_FACTOR_KIND_H_
#define OBSLAM_SOLVER_FACTOR_KIND_H_

// The kinds of factor of the smoother's problem (smoother_problem.h), the
// parameter blocks each sees, and how each behaves under the gauge group
// G = (yaw about up, translation) of yaw_translation.h.
//
//   kind                     blocks                      under G
//   kImu                     x_i, x_j, b_i               relative (invariant)
//   kBiasRandomWalk          b_i, b_j                    relative
//   kBiasPrior               b_0                         relative (biases are body-frame)
//   kLandmark                x_k, m_l                    relative (body-frame observation)
//   kPropagatedObservation   x_k, b_k, m_l               relative (a pixel or landmark observation
//                                                        between keyframes, propagated_*_factor.h)
//   kStatePrior              x_0                         absolute
//   kPositionFix             x_k                         absolute
//   kKnownLandmark           x_k, surveyed m_l (held)    absolute
//   kLandmarkPrior           m_l                         absolute (nav-frame position)
//
// A relative factor's residual is unchanged when G moves every nav state and
// estimated landmark; an absolute one's is not, so absolute factors alone fix
// the gauge. The data (what the measurements of the relative geometry say)
// are the IMU, bias random-walk and estimated-landmark observation factors.
// kImu and kPropagatedObservation see gravity, so a tilt of the world moves them.

#include <array>
#include <string>
#include <vector>

namespace obslam {

enum class FactorKind {
  kImu,
  kBiasRandomWalk,
  kBiasPrior,
  kLandmark,
  kPropagatedObservation,
  kStatePrior,
  kPositionFix,
  kKnownLandmark,
  kLandmarkPrior,
};
inline constexpr std::array<FactorKind, 9> kAllFactorKinds = {
    FactorKind::kImu,           FactorKind::kBiasRandomWalk, FactorKind::kBiasPrior,
    FactorKind::kLandmark,      FactorKind::kPropagatedObservation, FactorKind::kStatePrior,
    FactorKind::kPositionFix,   FactorKind::kKnownLandmark,  FactorKind::kLandmarkPrior};

// What a parameter block of a factor is.
enum class BlockRole {
  kNavState,          // x_k, moved by G
  kBias,              // b, body-frame: not moved
  kLandmark,          // estimated m_l, moved by G
  kSurveyedLandmark,  // held m_l: the absolute reference, not moved
  kAnchoredLandmark,  // inverse depth in a keyframe's camera (solve_form.h): moves
                      // with that keyframe, not by G itself
};

// The roles of a factor's parameter blocks, in its order (table above).
const std::vector<BlockRole>& BlockRoles(FactorKind kind);
bool MovedByGauge(BlockRole role);
// Absolute: sees the gauge (table above).
bool IsAbsolute(FactorKind kind);
// The data: kImu, kBiasRandomWalk, kLandmark, kPropagatedObservation.
bool IsData(FactorKind kind);
// For reports: "the IMU factors", "the first-state prior", ...
std::string ToString(FactorKind kind);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_FACTOR_KIND_H_
