obslam_add_test(
  NAME obslam_core_tests
  SOURCES
    camera_model_test.cc
    camera_simulator_test.cc
    chi_square_test.cc
    euroc_data_test.cc
    csv_readers_test.cc
    dataset_io_test.cc
    gaussian_noise_test.cc
    header_variants_test.cc
    imu_simulator_test.cc
    input_files_test.cc
    ins_error_model_test.cc
    io_fuzz_test.cc
    observation_schedule_test.cc
    output_folder_test.cc
    plausible_ranges_test.cc
    pose_file_scenario_test.cc
    pose_files_test.cc
    pwcs_segmentation_test.cc
    scenario_loader_test.cc
    segments_trajectory_test.cc
    so3_test.cc
    spline_trajectory_test.cc
    strapdown_ins_test.cc
    write_errors_test.cc
  DEPS obslam_core)
