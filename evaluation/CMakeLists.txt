# What `obslam bench` and `obslam demo` run: the paper's figures, the Monte
# Carlo of RMSE and NEES, timing against map size, and the flights and timing
# helpers the benchmark programs share. Internal to the command line and the
# benchmarks: not installed.

# plot_figures.py compiled in as a string.
set(OBSLAM_PLOT_SCRIPT_FILE ${CMAKE_CURRENT_SOURCE_DIR}/plot_figures.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${OBSLAM_PLOT_SCRIPT_FILE})
file(READ ${OBSLAM_PLOT_SCRIPT_FILE} OBSLAM_PLOT_SCRIPT)
configure_file(src/plot_script.cc.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cc @ONLY)

obslam_add_library(
  NAME obslam_evaluation
  SOURCES
    ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cc
    src/bench_suite.cc
    src/figures.cc
    src/map_size_timing.cc
    src/monte_carlo.cc
    src/paper_reproduction.cc
    src/refine_figures.cc
  DEPS obslam_report obslam_solver Threads::Threads nlohmann_json::nlohmann_json)
