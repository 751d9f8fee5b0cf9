obslam_add_test(
  NAME obslam_apps_tests
  SOURCES bad_data_cli_test.cc bench_cli_test.cc cli_fuzz_test.cc ekf_cli_test.cc flags_cli_test.cc gauge_cli_test.cc
          imu_interval_cli_test.cc observability_cli_test.cc observability_dataset_cli_test.cc out_folder_cli_test.cc
          pinhole_cli_test.cc
          refine_cli_test.cc silent_results_cli_test.cc simulate_cli_test.cc
  DEPS nlohmann_json::nlohmann_json Eigen3::Eigen)
add_dependencies(obslam_apps_tests obslam)
