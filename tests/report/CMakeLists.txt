obslam_add_test(
  NAME obslam_report_tests
  SOURCES estimator_summary_test.cc truth_evaluation_test.cc
  DEPS obslam_report)
