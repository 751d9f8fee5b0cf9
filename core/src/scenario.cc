#include "obslam/core/scenario.h"

namespace obslam {

int Scenario::LandmarkIndex(int id) const {
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (landmarks[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

std::unique_ptr<Trajectory> MakeTrajectory(const Scenario& scenario) {
  return std::make_unique<SegmentsTrajectory>(scenario.initial, scenario.trajectory.segments,
                                              scenario.gravity_n());
}

}  // namespace obslam
