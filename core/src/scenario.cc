#include "obslam/core/scenario.h"

#include <algorithm>

#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/spline_trajectory.h"
#include "obslam/core/tum_io.h"

namespace obslam {

namespace {

// The recorded poses of a tum/euroc trajectory, cut to its window (and, with a
// real IMU log, to the time the log covers).
StatusOr<std::vector<StampedPose>> WindowedPoses(const Scenario& scenario) {
  const TrajectorySpec& spec = scenario.trajectory;
  std::vector<StampedPose> poses;
  if (spec.kind == TrajectorySpec::Kind::kTum) {
    StatusOr<std::vector<StampedPose>> tum = ReadTum(spec.pose_file);
    if (!tum.ok()) return tum.status();
    poses = std::move(tum).value();
  } else {
    StatusOr<std::vector<GroundTruthState>> gt = ReadEurocGroundTruth(spec.pose_file);
    if (!gt.ok()) return gt.status();
    for (const GroundTruthState& g : gt.value()) poses.push_back({g.t_ns, g.p_n, g.q_nb});
  }
  TimeNs begin = poses.front().t_ns + FromSeconds(spec.start_s);
  TimeNs end = spec.duration_s > 0.0 ? begin + FromSeconds(spec.duration_s) : poses.back().t_ns;
  if (!spec.imu_file.empty()) {
    StatusOr<std::vector<ImuSample>> imu = ReadImuCsv(spec.imu_file);
    if (!imu.ok()) return imu.status();
    begin = std::max(begin, imu.value().front().t_ns);
    end = std::min(end, imu.value().back().t_ns);
  }
  std::vector<StampedPose> window;
  for (const StampedPose& p : poses) {
    if (p.t_ns >= begin && p.t_ns <= end) window.push_back(p);
  }
  if (window.size() < 4) {
    return Status::Error(scenario.source + ": trajectory: fewer than 4 poses of " + spec.pose_file +
                         " in the window" + (spec.imu_file.empty() ? "" : " covered by " + spec.imu_file));
  }
  return window;
}

}  // namespace

int Scenario::LandmarkIndex(int id) const {
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

StatusOr<std::unique_ptr<Trajectory>> MakeTrajectory(const Scenario& scenario) {
  if (scenario.trajectory.kind == TrajectorySpec::Kind::kSegments) {
    std::unique_ptr<Trajectory> trajectory = std::make_unique<SegmentsTrajectory>(
        scenario.initial, scenario.trajectory.segments, scenario.gravity_n());
    return trajectory;
  }
  StatusOr<std::vector<StampedPose>> poses = WindowedPoses(scenario);
  if (!poses.ok()) return poses.status();
  StatusOr<SplineTrajectory> spline = SplineTrajectory::FromPoses(poses.value(), scenario.gravity_n());
  if (!spline.ok()) {
    return Status::Error(scenario.trajectory.pose_file + ": " + spline.status().message());
  }
  std::unique_ptr<Trajectory> trajectory = std::make_unique<SplineTrajectory>(std::move(spline).value());
  return trajectory;
}

}  // namespace obslam
