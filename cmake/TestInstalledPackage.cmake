# ctest's check of the package: installs the build into a fresh prefix,
# builds examples/consumer against it and runs the program. Run with -P and
#   -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DSANITIZE_FLAGS=...]
#   [-DPYTHON=interpreter -DPYTHON_DIR=module dir under the prefix [-DPRELOAD=libasan.so]]
# With PYTHON, the installed module is imported and runs a small analysis.
# (a sanitizer build's flags: the consumer must be compiled like the
# libraries, or inline code such as Eigen's aligned allocation differs).
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/consumer-build)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${build} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${SANITIZE_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${SANITIZE_FLAGS}")
run(${CMAKE_COMMAND} --build ${build})
run(${build}/paper_flight)
run(${build}/own_problem_gauges)
if(PYTHON)
  set(env PYTHONPATH=${prefix}/${PYTHON_DIR})
  if(PRELOAD)
    list(APPEND env LD_PRELOAD=${PRELOAD} ASAN_OPTIONS=detect_leaks=0)
  endif()
  run(${CMAKE_COMMAND} -E env ${env} ${PYTHON} -c
      "import obslam; r = obslam.observability(scenario='paper-case-1'); assert r['time_varying']['nullity'] == 4, r['time_varying']; print('python: import obslam from', obslam.__file__)")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
