include(GoogleTest)
set(OBSLAM_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# obslam_add_test(NAME <target> SOURCES ... DEPS ...): one test executable per
# module, each TEST registered with ctest.
function(obslam_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_include_directories(${ARG_NAME} PRIVATE ${OBSLAM_TESTS_DIR})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main obslam_options)
  target_compile_definitions(${ARG_NAME} PRIVATE
    OBSLAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OBSLAM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# A sanitizer build's Python module needs the ASan runtime loaded before the
# interpreter's libraries, and libstdc++ with it (ASan intercepts __cxa_throw
# and must find the real one at start-up; python3 does not link libstdc++):
# LD_PRELOAD for tests/python and the installed-package test.
if(OBSLAM_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                  OUTPUT_VARIABLE stdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(OBSLAM_SANITIZER_PRELOAD "${asan}:${stdcxx}")
endif()

add_subdirectory(core)
add_subdirectory(solver)
add_subdirectory(diagnostics)
add_subdirectory(report)
add_subdirectory(evaluation)
add_subdirectory(apps)
add_subdirectory(python)

# The installed package as a consumer uses it: cmake --install into a fresh
# prefix, examples/consumer built against it and run.
if(OBSLAM_SANITIZE)
  set(OBSLAM_CONSUMER_SANITIZE_FLAGS "-fsanitize=address,undefined")
endif()
set(OBSLAM_INSTALLED_PYTHON_ARGS)
if(TARGET obslam_python)
  set(OBSLAM_INSTALLED_PYTHON_ARGS -DPYTHON=${Python_EXECUTABLE} -DPYTHON_DIR=${OBSLAM_PYTHON_INSTALL_DIR})
  if(OBSLAM_SANITIZE)
    list(APPEND OBSLAM_INSTALLED_PYTHON_ARGS -DPRELOAD=${OBSLAM_SANITIZER_PRELOAD})
  endif()
endif()
add_test(NAME InstalledPackage.AConsumerProjectBuildsAndRuns
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/installed-package-test "-DSANITIZE_FLAGS=${OBSLAM_CONSUMER_SANITIZE_FLAGS}"
                 ${OBSLAM_INSTALLED_PYTHON_ARGS}
                 -P ${PROJECT_SOURCE_DIR}/cmake/TestInstalledPackage.cmake)
set_tests_properties(InstalledPackage.AConsumerProjectBuildsAndRuns PROPERTIES TIMEOUT 900)
