#include "obslam/solver/pixel_track_warnings.h"

#include "obslam/core/text_table.h"
#include "solve_form.h"

namespace obslam {

namespace {
constexpr double kLandmarkAtInfinityM = 0.1 / internal::kMinInverseDepth;
}  // namespace

std::vector<std::string> PixelTrackWarnings(const SmootherProblem& p) {
  std::vector<std::string> warnings;
  if (p.dataset().config.camera.model != CameraModel::kPinhole) return warnings;
  if (p.untriangulated_tracks() > 0 || p.untriangulated_pixels() > 0) {
    warnings.push_back(std::to_string(p.untriangulated_tracks()) + " of " +
                       std::to_string(p.num_landmarks() + p.untriangulated_tracks()) + " pixel tracks (" +
                       std::to_string(p.untriangulated_pixels()) +
                       " pixels) were left out: not triangulated from the trajectory (a single view, parallax "
                       "below 1 degree, or behind a camera) or outside the lens model");
  }
  int far = 0;
  for (int l = 0; l < p.num_landmarks(); ++l) {
    if (!p.landmark_known(l) && (p.Landmark(l) - p.State(p.first_keyframe(l)).p_n).norm() > kLandmarkAtInfinityM) {
      ++far;
    }
  }
  if (far > 0) {
    warnings.push_back(std::to_string(far) + " of " + std::to_string(p.num_landmarks()) +
                       " pixel-track landmarks lie beyond " + FormatG(kLandmarkAtInfinityM / 1000.0, 3) +
                       " km of the camera that first saw them: their parallax fixes no depth (their bearings "
                       "still inform the attitude; their positions, along their rays, mean nothing)");
  }
  return warnings;
}

}  // namespace obslam
