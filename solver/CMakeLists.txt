obslam_add_library(
  NAME obslam_solver
  SOURCES
    src/batch_smoother.cc
    src/bias_mode.cc
    src/ekf_options.cc
    src/ekf_run.cc
    src/error_state_ekf.cc
    src/filter_divergence.cc
    src/frame_pose_noise.cc
    src/filter_initialization.cc
    src/factor_kind.cc
    src/gauge_block.cc
    src/gauge_transformed_cost.cc
    src/imu_factor.cc
    src/imu_preintegration.cc
    src/inertial_alignment.cc
    src/information_at_solution.cc
    src/filter_alignment.cc
    src/pixel_alignment.cc
    src/pixel_track_warnings.cc
    src/landmark_factor.cc
    src/linear_error_state_problem.cc
    src/marginal_covariance.cc
    src/noise_consistency.cc
    src/noise_estimation.cc
    src/normal_matrix.cc
    src/nav_state_manifold.cc
    src/prior_factors.cc
    src/refine.cc
    src/inverse_depth_factor.cc
    src/propagated_inverse_depth_factor.cc
    src/propagated_landmark_factor.cc
    src/propagated_pose.cc
    src/propagated_reprojection_factor.cc
    src/reprojection_factor.cc
    src/smoother_options.cc
    src/selected_inverse.cc
    src/smoother_problem.cc
    src/sparse_normal_cholesky.cc
    src/solve_form.cc
    src/tilted_gravity_cost.cc
  DEPS obslam_core Ceres::ceres)
# CHOLMOD for the marginal covariances (cmake/ObslamSuiteSparse.cmake).
target_link_libraries(obslam_solver PRIVATE obslam::cholmod)
