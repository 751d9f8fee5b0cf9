#include "obslam/core/pixel_track_simulator.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "obslam/core/gaussian_noise.h"

namespace obslam {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinOutlierOffsetPx = 10.0;
constexpr double kMaxOutlierOffsetPx = 50.0;
constexpr std::uint64_t kMismatchStream = 0x9e3779b97f4a7c15ULL;

struct LiveTrack {
  int landmark = 0;  // index into the landmarks
  TimeNs end_ns = 0;
  bool outlier = false;
  std::vector<Eigen::Vector2d> offset;  // per camera, outliers only
};

}  // namespace

SimulatedTracks SimulatePixelTracks(const CameraSpec& camera, const std::vector<LandmarkSpec>& landmarks,
                                    const Trajectory& trajectory, const ObservationSchedule& schedule,
                                    std::uint64_t seed) {
  GaussianNoise rng(seed);
  // Mismatches are drawn from a stream of their own: a dataset with outliers
  // is the same dataset without them (tracks, lengths, noise) with some
  // tracks displaced, so the two estimates can be compared pair-wise.
  GaussianNoise mismatch_rng(seed ^ kMismatchStream);
  const PixelTrackSpec& spec = camera.tracks;
  const std::size_t num_cameras = camera.pinhole_cameras.size();
  std::vector<bool> tracked(landmarks.size(), false);
  std::vector<LiveTrack> live;
  SimulatedTracks out;
  std::vector<std::vector<PixelObservation>> per_camera(num_cameras);
  for (const CameraEpoch& epoch : schedule.epochs) {
    const NavState x = trajectory.Sample(epoch.t_ns).state;
    const auto y_b = [&](int l) {
      return Eigen::Vector3d(x.C_nb.transpose() * (landmarks[static_cast<std::size_t>(l)].m_n - x.p_n));
    };
    const auto in_view = [&](int l) {
      for (std::size_t c = 0; c < num_cameras; ++c) {
        if (InPinholeView(camera, c, y_b(l))) return true;
      }
      return false;
    };
    // Tracks end at their length or when their landmark leaves the view.
    live.erase(std::remove_if(live.begin(), live.end(),
                              [&](const LiveTrack& t) { return epoch.t_ns >= t.end_ns || !in_view(t.landmark); }),
               live.end());
    // New tracks on landmarks in view that no track has followed, in random order.
    std::vector<int> candidates;
    for (int l : epoch.landmarks) {
      if (!tracked[static_cast<std::size_t>(l)]) candidates.push_back(l);
    }
    for (std::size_t i = 0; i < candidates.size() && static_cast<int>(live.size()) < spec.per_frame; ++i) {
      const std::size_t pick = i + static_cast<std::size_t>(rng.Uniform() * static_cast<double>(candidates.size() - i));
      std::swap(candidates[i], candidates[pick]);  // Fisher-Yates, one step
      LiveTrack t;
      t.landmark = candidates[i];
      const double length_s = spec.min_length_s + rng.Uniform() * (spec.max_length_s - spec.min_length_s);
      t.end_ns = epoch.t_ns + FromSeconds(length_s);
      t.outlier = mismatch_rng.Uniform() < spec.outlier_fraction;
      if (t.outlier) {
        for (std::size_t c = 0; c < num_cameras; ++c) {
          const double angle = 2.0 * kPi * mismatch_rng.Uniform();
          const double length =
              kMinOutlierOffsetPx + (kMaxOutlierOffsetPx - kMinOutlierOffsetPx) * mismatch_rng.Uniform();
          t.offset.emplace_back(length * std::cos(angle), length * std::sin(angle));
        }
        out.outlier_track_ids.push_back(landmarks[static_cast<std::size_t>(t.landmark)].id);
      }
      tracked[static_cast<std::size_t>(t.landmark)] = true;
      ++out.num_tracks;
      live.push_back(std::move(t));
    }
    for (auto& rows : per_camera) rows.clear();
    for (const LiveTrack& t : live) {
      const Eigen::Vector3d y = y_b(t.landmark);
      for (std::size_t c = 0; c < num_cameras; ++c) {
        Eigen::Vector2d uv;
        if (!InPinholeView(camera, c, y, &uv)) continue;
        const double du = rng.Standard();
        const double dv = rng.Standard();
        uv += camera.pixel_noise * Eigen::Vector2d(du, dv);
        if (t.outlier) uv += t.offset[c];
        if (!camera.pinhole_cameras[c].InImage(uv)) continue;
        per_camera[c].push_back(
            {epoch.t_ns, static_cast<int>(c), landmarks[static_cast<std::size_t>(t.landmark)].id, uv});
      }
    }
    for (auto& rows : per_camera) {
      std::sort(rows.begin(), rows.end(),
                [](const PixelObservation& a, const PixelObservation& b) { return a.track_id < b.track_id; });
      out.observations.insert(out.observations.end(), rows.begin(), rows.end());
    }
  }
  std::sort(out.outlier_track_ids.begin(), out.outlier_track_ids.end());
  return out;
}

}  // namespace obslam
