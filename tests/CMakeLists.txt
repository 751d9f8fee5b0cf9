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

add_subdirectory(core)
add_subdirectory(solver)
add_subdirectory(diagnostics)
add_subdirectory(evaluation)
add_subdirectory(apps)

# The installed package as a consumer uses it: cmake --install into a fresh
# prefix, examples/consumer built against it and run.
if(OBSLAM_SANITIZE)
  set(OBSLAM_CONSUMER_SANITIZE_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME InstalledPackage.AConsumerProjectBuildsAndRuns
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/installed-package-test "-DSANITIZE_FLAGS=${OBSLAM_CONSUMER_SANITIZE_FLAGS}"
                 -P ${PROJECT_SOURCE_DIR}/cmake/TestInstalledPackage.cmake)
set_tests_properties(InstalledPackage.AConsumerProjectBuildsAndRuns PROPERTIES TIMEOUT 900)
