obslam_add_library(
  NAME obslam_diagnostics
  SOURCES
    src/observed_flight.cc
    src/dataset_gauges.cc
    src/dense_tom.cc
    src/gauge_analysis.cc
    src/gauge_coordinates.cc
    src/gauge_directions.cc
    src/gauge_report.cc
    src/gauge_tom_comparison.cc
    src/jacobian_null_space.cc
    src/lapack_svd.cc
    src/landmark_eliminated_tom.cc
    src/numerical_rank.cc
    src/observability_analysis.cc
    src/observability_over_time.cc
    src/observability_report.cc
    src/observable_modes.cc
    src/problem_gauges.cc
    src/problem_jacobian.cc
    src/pwcs_observability.cc
    src/shifted_qr.cc
    src/state_layout.cc
    src/subspace.cc
    src/time_varying_observability.cc
    src/world_motions.cc
  DEPS obslam_core obslam_solver nlohmann_json::nlohmann_json)
# SuiteSparseQR for the null space of large Jacobians
# (cmake/ObslamSuiteSparse.cmake), LAPACK for dense SVDs (src/lapack_svd.h).
target_link_libraries(obslam_diagnostics PRIVATE obslam::spqr LAPACK::LAPACK)
