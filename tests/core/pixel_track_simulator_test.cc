#include "obslam/core/pixel_track_simulator.h"

#include <map>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "obslam/core/scenario_loader.h"
#include "obslam/core/so3.h"

namespace obslam {
namespace {

// A 20 s flight east, swerving north and back, through a field of landmarks, seen by a forward
// stereo pair (body x forward; camera z = body x, camera x = -body y).
Scenario StereoFlight(double pixel_noise, double outlier_fraction, int per_frame) {
  const std::string yaml =
      "name: stereo\n"
      "initial: {position: [0, 0, 2], velocity: [2, 0, 0]}\n"
      "trajectory: {kind: segments, segments: [{duration: 10, specific_force: [0, 0.3, 9.81]},"
      " {duration: 10, specific_force: [0.2, -0.3, 9.81]}]}\n"
      "landmarks: {random: {count: 3000, min: [0, -30, -5], max: [80, 30, 10], seed: 3}}\n"
      "imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}\n"
      "camera:\n  model: pinhole\n  rate_hz: 10\n  pixel_noise: " +
      std::to_string(pixel_noise) +
      "\n  cameras:\n"
      "    - {T_BS: [0, 0, 1, 0, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
      "       intrinsics: [400, 400, 319.5, 239.5], distortion_model: radial-tangential,\n"
      "       distortion_coefficients: [-0.2, 0.05, 0.001, -0.001]}\n"
      "    - {T_BS: [0, 0, 1, 0, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],\n"
      "       intrinsics: [410, 405, 320, 240], distortion_model: none}\n"
      "  tracks: {per_frame: " +
      std::to_string(per_frame) + ", length_s: [1, 3], outlier_fraction: " + std::to_string(outlier_fraction) +
      ", range: [0.5, 40]}\n";
  StatusOr<Scenario> s = LoadScenarioFromString(yaml, "stereo.yaml");
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.value();
}

struct Simulated {
  Scenario scenario;
  std::unique_ptr<Trajectory> trajectory;
  SimulatedTracks tracks;
};

Simulated Simulate(double pixel_noise, double outlier_fraction, int per_frame, std::uint64_t seed = 5) {
  Simulated s{StereoFlight(pixel_noise, outlier_fraction, per_frame), nullptr, {}};
  s.trajectory = MakeTrajectory(s.scenario).value();
  const ObservationSchedule schedule = BuildObservationSchedule(s.scenario, *s.trajectory).value();
  s.tracks = SimulatePixelTracks(s.scenario.camera, s.scenario.landmarks, *s.trajectory, schedule, seed);
  return s;
}

// The exact pixel of landmark `id` in camera c at time t.
Eigen::Vector2d TruePixel(const Simulated& s, const PixelObservation& o) {
  const NavState x = s.trajectory->Sample(o.t_ns).state;
  const LandmarkSpec& lm = s.scenario.landmarks[static_cast<std::size_t>(s.scenario.LandmarkIndex(o.track_id))];
  const PinholeCamera& camera = s.scenario.camera.pinhole_cameras[static_cast<std::size_t>(o.camera)];
  Eigen::Vector2d uv;
  EXPECT_TRUE(camera.Project(camera.CameraFromBody(x.C_nb.transpose() * (lm.m_n - x.p_n)), &uv));
  return uv;
}

TEST(PixelTrackSimulator, ExactPixelsAreTheProjectionsOfTheTrueLandmarks) {
  const Simulated s = Simulate(0.0, 0.0, 60);
  ASSERT_GT(s.tracks.observations.size(), 5000u);
  std::set<int> cameras;
  for (const PixelObservation& o : s.tracks.observations) {
    cameras.insert(o.camera);
    EXPECT_LT((o.uv - TruePixel(s, o)).norm(), 1e-9) << "track " << o.track_id;
    EXPECT_TRUE(s.scenario.camera.pinhole_cameras[static_cast<std::size_t>(o.camera)].InImage(o.uv));
  }
  EXPECT_EQ(cameras, (std::set<int>{0, 1}));
}

TEST(PixelTrackSimulator, TracksFollowTheFrontendModel) {
  const int per_frame = 60;
  const Simulated s = Simulate(1.0, 0.0, per_frame);
  // Per epoch at most per_frame tracks, seen by one camera or both (the
  // undistorted camera 1 has the narrower view); per track one contiguous run
  // of epochs (a landmark is tracked once), no longer than 3 s.
  std::map<TimeNs, std::set<int>> tracks_at;
  std::map<int, std::set<TimeNs>> epochs_of_track;
  TimeNs previous = 0;
  for (const PixelObservation& o : s.tracks.observations) {
    EXPECT_GE(o.t_ns, previous);
    previous = o.t_ns;
    tracks_at[o.t_ns].insert(o.track_id);
    epochs_of_track[o.track_id].insert(o.t_ns);
  }
  int full = 0;
  for (const auto& [t, ids] : tracks_at) {
    EXPECT_LE(static_cast<int>(ids.size()), per_frame);
    full += static_cast<int>(ids.size()) >= per_frame - 2;  // a few lost to noise at the image border
  }
  EXPECT_GT(full, static_cast<int>(tracks_at.size()) * 9 / 10) << "the tracker keeps its tracks per frame";
  const TimeNs period = 100'000'000;
  double total_length = 0.0;
  for (const auto& [id, times] : epochs_of_track) {
    const TimeNs span = *times.rbegin() - *times.begin();
    EXPECT_LE(span, 3'000'000'000) << "track " << id;
    // Gaps only where noise pushed a pixel out of both images: at most one epoch.
    TimeNs last = *times.begin();
    for (TimeNs t : times) {
      EXPECT_LE(t - last, 2 * period) << "track " << id << " resumed after a gap";
      last = t;
    }
    total_length += 1e-9 * static_cast<double>(span);
  }
  // Every track started is reported, but for those noise pushed out of the
  // image at their only epoch.
  EXPECT_LE(static_cast<int>(epochs_of_track.size()), s.tracks.num_tracks);
  EXPECT_GT(static_cast<int>(epochs_of_track.size()), s.tracks.num_tracks * 95 / 100);
  EXPECT_GT(total_length / static_cast<double>(epochs_of_track.size()), 0.5);
  // Noise is the pixel noise: the errors' spread is 1 px per axis.
  double sum_squares = 0.0;
  for (const PixelObservation& o : s.tracks.observations) sum_squares += (o.uv - TruePixel(s, o)).squaredNorm();
  EXPECT_NEAR(std::sqrt(sum_squares / (2.0 * static_cast<double>(s.tracks.observations.size()))), 1.0, 0.02);
}

TEST(PixelTrackSimulator, OutlierTracksAreOffsetByTenToFiftyPixels) {
  const Simulated s = Simulate(0.0, 0.2, 60);
  const std::set<int> outliers(s.tracks.outlier_track_ids.begin(), s.tracks.outlier_track_ids.end());
  const double fraction = static_cast<double>(outliers.size()) / s.tracks.num_tracks;
  EXPECT_NEAR(fraction, 0.2, 0.05);
  std::map<std::pair<int, int>, Eigen::Vector2d> offset;  // per (track, camera)
  for (const PixelObservation& o : s.tracks.observations) {
    const Eigen::Vector2d error = o.uv - TruePixel(s, o);
    if (outliers.count(o.track_id) == 0) {
      EXPECT_LT(error.norm(), 1e-9);
      continue;
    }
    EXPECT_GE(error.norm(), 10.0 - 1e-9);
    EXPECT_LE(error.norm(), 50.0 + 1e-9);
    const auto [it, inserted] = offset.try_emplace({o.track_id, o.camera}, error);
    if (!inserted) {
      EXPECT_LT((it->second - error).norm(), 1e-9) << "one constant offset per track and camera";
    }
  }
}

// Outliers displace tracks of the outlier-free dataset and change nothing
// else, so the two can be compared pair-wise.
TEST(PixelTrackSimulator, OutliersDisplaceTracksOfTheCleanDatasetAndChangeNothingElse) {
  const Simulated clean = Simulate(1.0, 0.0, 40, 9);
  const Simulated mismatched = Simulate(1.0, 0.1, 40, 9);
  ASSERT_FALSE(mismatched.tracks.outlier_track_ids.empty());
  EXPECT_EQ(clean.tracks.num_tracks, mismatched.tracks.num_tracks);
  const std::set<int> outliers(mismatched.tracks.outlier_track_ids.begin(), mismatched.tracks.outlier_track_ids.end());
  std::map<std::tuple<TimeNs, int, int>, Eigen::Vector2d> clean_pixels;
  for (const PixelObservation& o : clean.tracks.observations) clean_pixels[{o.t_ns, o.camera, o.track_id}] = o.uv;
  std::size_t inliers = 0;
  for (const PixelObservation& o : mismatched.tracks.observations) {
    const auto it = clean_pixels.find({o.t_ns, o.camera, o.track_id});
    if (outliers.count(o.track_id) > 0) {
      // (A displaced pixel may be inside the image where the clean one is not.)
      if (it != clean_pixels.end()) EXPECT_GE((o.uv - it->second).norm(), 10.0 - 1e-9);
      continue;
    }
    ASSERT_NE(it, clean_pixels.end()) << "an inlier pixel the clean dataset does not have";
    EXPECT_EQ(o.uv, it->second);
    ++inliers;
  }
  std::size_t clean_inliers = 0;
  for (const PixelObservation& o : clean.tracks.observations) clean_inliers += outliers.count(o.track_id) == 0;
  EXPECT_EQ(inliers, clean_inliers);
}

TEST(PixelTrackSimulator, ASeedReproducesTheTracksBitForBit) {
  const Simulated a = Simulate(1.0, 0.1, 40, 9);
  const Simulated b = Simulate(1.0, 0.1, 40, 9);
  const Simulated c = Simulate(1.0, 0.1, 40, 10);
  ASSERT_EQ(a.tracks.observations.size(), b.tracks.observations.size());
  for (std::size_t k = 0; k < a.tracks.observations.size(); ++k) {
    EXPECT_EQ(a.tracks.observations[k].uv, b.tracks.observations[k].uv);
    EXPECT_EQ(a.tracks.observations[k].track_id, b.tracks.observations[k].track_id);
  }
  EXPECT_EQ(a.tracks.outlier_track_ids, b.tracks.outlier_track_ids);
  EXPECT_NE(a.tracks.outlier_track_ids, c.tracks.outlier_track_ids);
}

}  // namespace
}  // namespace obslam
