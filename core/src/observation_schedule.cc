#include "obslam/core/observation_schedule.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace obslam {

namespace {
// y_b within the cone {y : axis . y >= cos(half angle) |y|}, y != 0.
bool InCone(const Eigen::Vector3d& axis_b, double cos_half_angle, const Eigen::Vector3d& y_b) {
  const double norm = y_b.norm();
  return norm > 0.0 && axis_b.dot(y_b) >= cos_half_angle * norm;
}

// The landmarks' nav-frame coordinates as arrays, for InCone over all of
// them at once (the cost of a schedule is epochs x landmarks of these tests).
class LandmarkArrays {
 public:
  explicit LandmarkArrays(const std::vector<LandmarkSpec>& landmarks)
      : x_(landmarks.size()), y_(landmarks.size()), z_(landmarks.size()),
        margin_(landmarks.size()), squared_norm_(landmarks.size()) {
    for (std::size_t l = 0; l < landmarks.size(); ++l) {
      x_[static_cast<Eigen::Index>(l)] = landmarks[l].m_n.x();
      y_[static_cast<Eigen::Index>(l)] = landmarks[l].m_n.y();
      z_[static_cast<Eigen::Index>(l)] = landmarks[l].m_n.z();
    }
  }

  // The indices of the landmarks m with r = m - p_n in the cone about axis_n:
  // InCone without the square root or a data-dependent branch, as
  // dot |dot| >= cos |cos| |r|^2 (dot = axis . r; r != 0).
  void AppendInCone(const Eigen::Vector3d& p_n, const Eigen::Vector3d& axis_n, double cos_half_angle,
                    std::vector<int>* seen) {
    squared_norm_ = (x_ - p_n.x()).square() + (y_ - p_n.y()).square() + (z_ - p_n.z()).square();
    margin_ = axis_n.x() * (x_ - p_n.x()) + axis_n.y() * (y_ - p_n.y()) + axis_n.z() * (z_ - p_n.z());
    margin_ = margin_ * margin_.abs() - cos_half_angle * std::abs(cos_half_angle) * squared_norm_;
    for (Eigen::Index l = 0; l < x_.size(); ++l) {
      if (margin_[l] >= 0.0 && squared_norm_[l] > 0.0) seen->push_back(static_cast<int>(l));
    }
  }

 private:
  Eigen::ArrayXd x_, y_, z_;
  Eigen::ArrayXd margin_, squared_norm_;  // scratch
};
}  // namespace

bool InFieldOfView(const CameraSpec& camera, const Eigen::Vector3d& y_b) {
  return camera.fov_half_angle_rad &&
         InCone(camera.mount_axis_b, std::cos(*camera.fov_half_angle_rad), y_b);
}

bool InPinholeView(const CameraSpec& camera, std::size_t c, const Eigen::Vector3d& y_b, Eigen::Vector2d* uv) {
  const PinholeCamera& pinhole = camera.pinhole_cameras[c];
  const Eigen::Vector3d p_c = pinhole.CameraFromBody(y_b);
  if (!(p_c.z() >= camera.tracks.min_range && p_c.z() <= camera.tracks.max_range)) return false;
  Eigen::Vector2d pixel;
  if (!pinhole.Project(p_c, &pixel) || !pinhole.InImage(pixel)) return false;
  if (uv != nullptr) *uv = pixel;
  return true;
}

StatusOr<ObservationSchedule> BuildObservationSchedule(const Scenario& scenario,
                                                       const Trajectory& trajectory,
                                                       std::size_t max_observations) {
  const TimeNs period = FromSeconds(1.0 / scenario.camera.rate_hz);
  if (period <= 0) return Status::Error(scenario.source + ": camera.rate_hz: period below 1 ns");
  const TimeNs start = trajectory.start_ns();
  const TimeNs end = trajectory.end_ns();
  const auto num_epochs = static_cast<std::size_t>((end - start + period - 1) / period);
  const std::size_t num_landmarks = scenario.landmarks.size();
  if (num_epochs > max_observations) {
    return Status::Error(scenario.source + ": " + std::to_string(num_epochs) +
                         " camera epochs exceed the limit of " + std::to_string(max_observations));
  }

  // Explicit schedule: landmark indices per segment.
  std::vector<std::vector<int>> per_segment;
  const SegmentsTrajectory* segments = dynamic_cast<const SegmentsTrajectory*>(&trajectory);
  if (scenario.visibility) {
    if (segments == nullptr) {
      return Status::Error(scenario.source + ": visibility: needs a segments trajectory");
    }
    for (const std::vector<int>& ids : *scenario.visibility) {
      std::vector<int> indices;
      for (int id : ids) indices.push_back(scenario.LandmarkIndex(id));
      std::sort(indices.begin(), indices.end());
      per_segment.push_back(std::move(indices));
    }
  }

  const double cos_half_angle =
      scenario.camera.fov_half_angle_rad ? std::cos(*scenario.camera.fov_half_angle_rad) : 2.0;
  LandmarkArrays landmarks_n(scenario.landmarks);
  ObservationSchedule schedule;
  schedule.epochs.reserve(num_epochs);
  for (TimeNs t = start; t < end; t += period) {
    CameraEpoch epoch;
    epoch.t_ns = t;
    if (scenario.visibility) {
      epoch.landmarks = per_segment[static_cast<std::size_t>(segments->SegmentAt(t))];
    } else if (scenario.camera.model == CameraModel::kPinhole) {
      const NavState x = trajectory.Sample(t).state;
      for (std::size_t l = 0; l < num_landmarks; ++l) {
        const Eigen::Vector3d y_b = x.C_nb.transpose() * (scenario.landmarks[l].m_n - x.p_n);
        for (std::size_t c = 0; c < scenario.camera.pinhole_cameras.size(); ++c) {
          if (InPinholeView(scenario.camera, c, y_b)) {
            epoch.landmarks.push_back(static_cast<int>(l));
            break;
          }
        }
      }
    } else {
      // In the nav frame: axis_b . (C^T r) = (C axis_b) . r, |C^T r| = |r|.
      const NavState x = trajectory.Sample(t).state;
      landmarks_n.AppendInCone(x.p_n, x.C_nb * scenario.camera.mount_axis_b, cos_half_angle, &epoch.landmarks);
    }
    schedule.num_observations += epoch.landmarks.size();
    if (schedule.num_observations > max_observations) {
      return Status::Error(scenario.source + ": more than " + std::to_string(max_observations) +
                           " landmark observations");
    }
    schedule.epochs.push_back(std::move(epoch));
  }
  return schedule;
}

}  // namespace obslam
