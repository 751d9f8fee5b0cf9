add_executable(obslam
  bench_command.cc
  commands.cc
  demo_command.cc
  ekf_command.cc
  flag_parser.cc
  flags.cc
  gauge_command.cc
  main.cc
  observability_command.cc
  refine_command.cc
  simulate_command.cc
  smoother_flags.cc)
target_link_libraries(obslam PRIVATE obslam_evaluation obslam_report obslam_diagnostics obslam_solver gflags obslam_options)
# The executable lands at build/obslam.
set_target_properties(obslam PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
