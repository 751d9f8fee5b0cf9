# Compile settings shared by every obslam target.

add_library(obslam_options INTERFACE)
target_compile_options(obslam_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wunused -Woverloaded-virtual -Wdouble-promotion -Wformat=2)
if(OBSLAM_SANITIZE)
  target_compile_options(obslam_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(obslam_options INTERFACE -fsanitize=address,undefined)
endif()

# obslam_add_library(NAME <target> SOURCES ... DEPS ...)
# A module library: public headers in include/obslam/<module>/, sources in src/.
function(obslam_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_library(${ARG_NAME} ${ARG_SOURCES})
  target_include_directories(${ARG_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${ARG_NAME} PUBLIC ${ARG_DEPS} PRIVATE obslam_options)
endfunction()
