obslam_add_test(
  NAME obslam_diagnostics_tests
  SOURCES
    bearing_tom_test.cc
    biased_observability_test.cc
    gauge_analysis_test.cc
    gauge_directions_test.cc
    gauge_random_test.cc
    jacobian_null_space_test.cc
    linear_error_state_problem_test.cc
    landmark_eliminated_tom_test.cc
    numerical_rank_test.cc
    observability_analysis_test.cc
    observability_properties_test.cc
    observable_modes_test.cc
    observability_over_time_test.cc
    observed_flight_test.cc
    problem_gauges_test.cc
    pixel_gauges_test.cc
    pwcs_observability_test.cc
    subspace_test.cc
    time_varying_observability_test.cc
  DEPS obslam_diagnostics)
