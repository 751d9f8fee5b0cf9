# The Python module's pytest suite, against build/python. In a sanitizer
# build the ASan runtime is preloaded (tests/CMakeLists.txt) and Python's own
# allocations are not leak-checked.
if(NOT TARGET obslam_python)
  return()
endif()
set(env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "OBSLAM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
if(OBSLAM_SANITIZE)
  list(APPEND env "LD_PRELOAD=${OBSLAM_SANITIZER_PRELOAD}" "ASAN_OPTIONS=detect_leaks=0")
endif()
foreach(file test_dataset test_estimators test_analyses)
  add_test(NAME Python.${file}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/${file}-tmp ${CMAKE_CURRENT_SOURCE_DIR}/${file}.py)
  set_tests_properties(Python.${file} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 900)
endforeach()
