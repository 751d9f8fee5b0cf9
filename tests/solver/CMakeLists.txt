obslam_add_test(
  NAME obslam_solver_tests
  SOURCES
    batch_smoother_test.cc
    error_state_ekf_biases_test.cc
    ekf_gate_test.cc
    ekf_pixels_test.cc
    ekf_run_test.cc
    error_state_ekf_test.cc
    filter_alignment_test.cc
    filter_divergence_test.cc
    filter_initialization_test.cc
    frame_pose_noise_test.cc
    gauge_block_test.cc
    factor_jacobians_test.cc
    imu_preintegration_test.cc
    inertial_alignment_test.cc
    information_at_solution_test.cc
    marginal_covariance_test.cc
    noise_consistency_test.cc
    normal_matrix_test.cc
    nav_state_manifold_test.cc
    pixel_refine_test.cc
    refine_test.cc
    inverse_depth_factor_test.cc
    keyframe_interval_test.cc
    propagated_landmark_factor_test.cc
    propagated_reprojection_factor_test.cc
    reprojection_factor_test.cc
    selected_inverse_test.cc
    smoother_consistency_test.cc
    solve_form_test.cc
    sparse_normal_cholesky_test.cc
    tilted_gravity_cost_test.cc
  DEPS obslam_solver obslam_evaluation GTest::gmock)
# Tests of internal classes (filter_initialization_test.cc, information_at_solution_test.cc,
# normal_matrix_test.cc, selected_inverse_test.cc) include the module's private headers, as the
# module's own sources do.
target_include_directories(obslam_solver_tests PRIVATE ${PROJECT_SOURCE_DIR}/solver/src)
