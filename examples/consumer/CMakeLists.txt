# A project of its own that builds against an installed obslam:
#   cmake --install build --prefix P
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=P
#   cmake --build consumer-build && consumer-build/paper_flight && consumer-build/own_problem_gauges
cmake_minimum_required(VERSION 3.22)
project(obslam_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(obslam 0.1 REQUIRED)
add_executable(paper_flight paper_flight.cc)
target_link_libraries(paper_flight PRIVATE obslam::diagnostics)
add_executable(own_problem_gauges own_problem_gauges.cc)
target_link_libraries(own_problem_gauges PRIVATE obslam::diagnostics)
