#ifndef OBSLAM_CORE_PIXEL_TRACK_SIMULATOR_H_
#define OBSLAM_CORE_PIXEL_TRACK_SIMULATOR_H_

// Pixel feature tracks along a true trajectory, as a frontend would report
// them from a pinhole camera's images (the tracking model: scenario.h,
// PixelTrackSpec): at each epoch of the observation schedule
// (observation_schedule.h) the live tracks, each landmark's pixel in every
// camera that sees it,
//   uv = pi_c(C_bc^T (C_nb^T (m_n - p_n) - r_b)) + N(0, pixel_noise^2 I) (+ the outlier offset),
// kept when inside the image. Rows in time order, then camera, then track id.
// Seeded and reproducible bit for bit (gaussian_noise.h); zero noise gives
// exact pixels. The outliers are drawn apart from the rest: the same seed with
// another outlier_fraction gives the same tracks and noise, some displaced.

#include <cstdint>
#include <vector>

#include "obslam/core/observation_schedule.h"
#include "obslam/core/pixel_observation.h"
#include "obslam/core/scenario.h"
#include "obslam/core/trajectory.h"

namespace obslam {

struct SimulatedTracks {
  std::vector<PixelObservation> observations;
  std::vector<int> outlier_track_ids;  // ascending
  int num_tracks = 0;
};

SimulatedTracks SimulatePixelTracks(const CameraSpec& camera, const std::vector<LandmarkSpec>& landmarks,
                                    const Trajectory& trajectory, const ObservationSchedule& schedule,
                                    std::uint64_t seed);

}  // namespace obslam

#endif  // OBSLAM_CORE_PIXEL_TRACK_SIMULATOR_H_
