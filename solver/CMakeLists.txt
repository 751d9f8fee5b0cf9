obslam_add_library(
  NAME obslam_solver
  SOURCES
    src/imu_factor.cc
    src/imu_preintegration.cc
    src/landmark_factor.cc
    src/nav_state_manifold.cc
    src/prior_factors.cc
  DEPS obslam_core Ceres::ceres)
