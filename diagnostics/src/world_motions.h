#ifndef OBSLAM_DIAGNOSTICS_SRC_WORLD_MOTIONS_H_
#define OBSLAM_DIAGNOSTICS_SRC_WORLD_MOTIONS_H_

// The candidate directions of problem_gauges.h built from a spec's tags: the
// derivative of every tagged block's own parameters under a unit translation
// of the world along x, y, z, a unit rotation about its x, y, z axes through
// the origin, and a unit relative scaling (the header states how each role
// moves).

#include <vector>

#include "obslam/diagnostics/problem_gauges.h"

namespace obslam::internal {

// Parameters a role needs: 4 for a quaternion attitude, 3 otherwise.
int RoleSize(const ProblemGaugeSpec::Tagged& t);

// translation_x/y/z, roll, pitch, yaw, scale; those that move no tagged block
// are left out.
std::vector<CandidateDirection> WorldMotions(const ProblemGaugeSpec& spec);

}  // namespace obslam::internal

#endif  // OBSLAM_DIAGNOSTICS_SRC_WORLD_MOTIONS_H_
