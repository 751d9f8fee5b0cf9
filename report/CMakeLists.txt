# The estimators' reports as JSON (summary.json): built above solver/, for
# the command line, evaluation/ and the Python module. Internal: not installed.
obslam_add_library(
  NAME obslam_report
  SOURCES src/estimator_summary.cc src/noise_scales.cc src/truth_evaluation.cc
  DEPS obslam_solver nlohmann_json::nlohmann_json)
