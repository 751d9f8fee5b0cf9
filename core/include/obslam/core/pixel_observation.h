#ifndef OBSLAM_CORE_PIXEL_OBSERVATION_H_
#define OBSLAM_CORE_PIXEL_OBSERVATION_H_

// One feature-track measurement of a pinhole camera (pinhole_camera.h): the
// track `track_id`, which names one landmark across time and cameras, seen by
// camera `camera` (0 = cam0, 1 = cam1 of a stereo pair) at the raw pixel uv
// [px], origin at the centre of the top-left pixel, u right, v down.

#include <Eigen/Core>

#include "obslam/core/time.h"

namespace obslam {

struct PixelObservation {
  TimeNs t_ns = 0;
  int camera = 0;
  int track_id = 0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
};

}  // namespace obslam

#endif  // OBSLAM_CORE_PIXEL_OBSERVATION_H_
