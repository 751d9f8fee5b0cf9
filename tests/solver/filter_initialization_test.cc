// The filter initialisation's thinning (solver/src/filter_initialization.h):
// the pass sees every k-th landmark or pixel track by id and every surveyed
// landmark, whatever its id.

#include "filter_initialization.h"

#include <set>

#include <gtest/gtest.h>

namespace obslam::internal {
namespace {

TEST(WithEveryKthTrack, KeepsEveryKthLandmarkAndEverySurveyedOne) {
  Dataset d;
  d.landmarks.emplace();
  for (int id = 0; id < 40; ++id) d.landmarks->push_back({id, Eigen::Vector3d(id, 0.0, 0.0), id % 7 == 3});
  for (int epoch = 0; epoch < 5; ++epoch) {
    for (int id = 0; id < 40; ++id) {
      d.observations.push_back({FromSeconds(0.1 * epoch), id, Eigen::Vector3d(1.0, 2.0, 3.0)});
      d.pixel_observations.push_back({FromSeconds(0.1 * epoch), 0, id, Eigen::Vector2d(10.0, 20.0)});
    }
  }
  const int stride = 4;
  std::set<int> expected;
  for (int id = 0; id < 40; ++id) {
    if (id % stride == 0 || id % 7 == 3) expected.insert(id);
  }
  ASSERT_GT(expected.size(), 10u);
  const Dataset thinned = WithEveryKthTrack(d, stride);
  std::set<int> observed, tracked;
  for (const Observation& o : thinned.observations) observed.insert(o.landmark_id);
  for (const PixelObservation& o : thinned.pixel_observations) tracked.insert(o.track_id);
  EXPECT_EQ(observed, expected);
  EXPECT_EQ(tracked, expected);
  // Each kept landmark keeps every one of its observations.
  EXPECT_EQ(thinned.observations.size(), 5 * expected.size());
  EXPECT_EQ(thinned.pixel_observations.size(), 5 * expected.size());
  // Stride 1 keeps everything.
  EXPECT_EQ(WithEveryKthTrack(d, 1).observations.size(), d.observations.size());
}

}  // namespace
}  // namespace obslam::internal
