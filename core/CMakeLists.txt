# Built-in scenarios: scenarios/*.yaml compiled in as strings.
file(GLOB OBSLAM_SCENARIO_FILES ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${OBSLAM_SCENARIO_FILES} ${PROJECT_SOURCE_DIR}/scenarios)
set(OBSLAM_BUILTIN_SCENARIO_ENTRIES "")
foreach(file ${OBSLAM_SCENARIO_FILES})
  get_filename_component(name ${file} NAME_WE)
  file(READ ${file} text)
  string(APPEND OBSLAM_BUILTIN_SCENARIO_ENTRIES
         "      {\"${name}\", R\"OBSLAM_YAML(${text})OBSLAM_YAML\"},\n")
endforeach()
configure_file(src/builtin_scenarios.cc.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cc @ONLY)

obslam_add_library(
  NAME obslam_core
  SOURCES
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cc
    src/camera_calibration.cc
    src/camera_model.cc
    src/camera_simulator.cc
    src/chi_square.cc
    src/csv_header.cc
    src/csv_reader.cc
    src/dataset_io.cc
    src/dataset_yaml.cc
    src/euroc_groundtruth.cc
    src/file_io.cc
    src/file_lock.cc
    src/imu_csv.cc
    src/imu_simulator.cc
    src/ins_bias_error_model.cc
    src/ins_error_model.cc
    src/landmarks_csv.cc
    src/lens_distortion.cc
    src/message_text.cc
    src/observation_schedule.cc
    src/observations_csv.cc
    src/output_folder.cc
    src/output_marker.cc
    src/pinhole_camera.cc
    src/pixel_track_simulator.cc
    src/plausible_ranges.cc
    src/position_fixes_csv.cc
    src/pwcs_model.cc
    src/pwcs_segmentation.cc
    src/regular_file.cc
    src/resident_memory.cc
    src/scenario.cc
    src/scenario_loader.cc
    src/segments_trajectory.cc
    src/sensor_yaml.cc
    src/simulation.cc
    src/so3.cc
    src/spline_trajectory.cc
    src/strapdown_ins.cc
    src/text_table.cc
    src/trajectory_estimate.cc
    src/tracks_csv.cc
    src/trajectory_evaluation.cc
    src/triangulation.cc
    src/tum_io.cc
    src/yaml_fields.cc
    src/yaw_translation.cc
  DEPS Eigen3::Eigen glog::glog yaml-cpp)
