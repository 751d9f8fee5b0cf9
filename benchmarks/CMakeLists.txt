# The benchmark programs: each prints its figures (medians of several runs).
# Built with OBSLAM_BUILD_BENCHMARKS; what they share with `obslam bench` is in
# evaluation/.

function(obslam_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE obslam_evaluation obslam_diagnostics obslam_solver gflags obslam_options)
endfunction()

obslam_add_benchmark(bias_observability bias_observability.cc)
obslam_add_benchmark(dataset_io dataset_io.cc)
obslam_add_benchmark(dense_flight dense_flight.cc)
obslam_add_benchmark(ekf_gating ekf_gating.cc)
obslam_add_benchmark(null_space_scale null_space_scale.cc)
obslam_add_benchmark(observability_scale observability_scale.cc)
obslam_add_benchmark(pixel_consistency pixel_consistency.cc)
obslam_add_benchmark(pixel_scale pixel_scale.cc)
obslam_add_benchmark(smoother_scale smoother_scale.cc)

# Smoke runs (tiny sizes) keep the benchmark programs working; they time nothing.
if(OBSLAM_BUILD_TESTS)
  add_test(NAME BenchmarkSmoke.observability_scale
           COMMAND observability_scale --runs=1 --duration_s=30 --landmarks=30 --compare_max_s=20)
  add_test(NAME BenchmarkSmoke.dataset_io COMMAND dataset_io --runs=1 --duration_s=20 --landmarks=20)
  add_test(NAME BenchmarkSmoke.ekf_gating COMMAND ekf_gating --runs=2)
  add_test(NAME BenchmarkSmoke.bias_observability COMMAND bias_observability --random=0 --only=paper-case-3)
  add_test(NAME BenchmarkSmoke.smoother_scale COMMAND smoother_scale --runs=1 --quick)
  add_test(NAME BenchmarkSmoke.pixel_consistency COMMAND pixel_consistency --runs=1 --cameras=mono --threads=1)
  add_test(NAME BenchmarkSmoke.pixel_scale COMMAND pixel_scale --lengths=8 --threads=1)
  add_test(NAME BenchmarkSmoke.dense_flight COMMAND dense_flight --lengths=8 --rates=5 --rate_length=8 --landmarks=40)
  add_test(NAME BenchmarkSmoke.null_space_scale
           COMMAND null_space_scale --runs=1 --duration_s=30 --landmarks=50 --compare_s=10)
endif()
