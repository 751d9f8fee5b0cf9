obslam_add_test(
  NAME obslam_core_tests
  SOURCES
    camera_model_test.cc
    ins_error_model_test.cc
    observation_schedule_test.cc
    scenario_loader_test.cc
    segments_trajectory_test.cc
    so3_test.cc
  DEPS obslam_core)
