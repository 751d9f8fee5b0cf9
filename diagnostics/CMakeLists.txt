obslam_add_library(
  NAME obslam_diagnostics
  SOURCES
    src/dense_tom.cc
    src/gauge_directions.cc
    src/landmark_eliminated_tom.cc
    src/numerical_rank.cc
    src/observability_analysis.cc
    src/observability_report.cc
    src/observable_modes.cc
    src/pwcs_observability.cc
    src/state_layout.cc
    src/subspace.cc
    src/time_varying_observability.cc
  DEPS obslam_core nlohmann_json::nlohmann_json)
