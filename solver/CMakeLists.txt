obslam_add_library(
  NAME obslam_solver
  SOURCES
    src/batch_smoother.cc
    src/gauge_transform.cc
    src/imu_factor.cc
    src/imu_preintegration.cc
    src/landmark_factor.cc
    src/nav_state_manifold.cc
    src/prior_factors.cc
    src/smoother_options.cc
    src/smoother_problem.cc
  DEPS obslam_core Ceres::ceres)
