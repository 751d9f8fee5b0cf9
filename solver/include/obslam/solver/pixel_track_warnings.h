#ifndef OBSLAM_SOLVER_PIXEL_TRACK_WARNINGS_H_
#define OBSLAM_SOLVER_PIXEL_TRACK_WARNINGS_H_

// What a pixel-track problem leaves out or cannot place, said as warnings by
// every command that builds and solves one (refine, gauge):
//   - the tracks not triangulated from the trajectory (a single view,
//     parallax below 1 degree, behind a camera) and the pixels outside the
//     lens model, which the problem does not hold;
//   - the landmarks at infinity in the estimate (a solve sends them there):
//     farther from the keyframe that first saw them than a tenth of the
//     inverse-depth floor's distance (solve_form.h: 100 km), whose parallax
//     fixes no depth: their bearings still inform the attitude, their
//     positions mean nothing.
// None for a problem without pixel tracks.

#include <string>
#include <vector>

#include "obslam/solver/smoother_problem.h"

namespace obslam {

std::vector<std::string> PixelTrackWarnings(const SmootherProblem& p);

}  // namespace obslam

#endif  // OBSLAM_SOLVER_PIXEL_TRACK_WARNINGS_H_
