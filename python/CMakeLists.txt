# The Python module `obslam` (pybind11): built when pybind11 and the Python
# headers are found (top-level CMakeLists.txt), into build/python/, installed
# into OBSLAM_PYTHON_INSTALL_DIR under the prefix.

# NO_EXTRAS: no link-time optimisation or stripping (a serial LTO link of
# the whole library per build; the libraries are optimised already).
pybind11_add_module(obslam_python MODULE NO_EXTRAS obslam_module.cc)
set_target_properties(obslam_python PROPERTIES OUTPUT_NAME obslam
                                               LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(obslam_python PRIVATE obslam_report obslam_diagnostics obslam_solver obslam_core obslam_options)

set(OBSLAM_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
    CACHE STRING "Where `cmake --install` puts the Python module, relative to the prefix")
install(TARGETS obslam_python LIBRARY DESTINATION ${OBSLAM_PYTHON_INSTALL_DIR})
