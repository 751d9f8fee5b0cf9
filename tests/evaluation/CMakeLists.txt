obslam_add_test(
  NAME obslam_evaluation_tests
  SOURCES
    figures_test.cc
    monte_carlo_test.cc
    paper_reproduction_test.cc
  DEPS obslam_evaluation)
