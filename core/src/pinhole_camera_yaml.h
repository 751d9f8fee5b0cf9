#ifndef OBSLAM_CORE_SRC_PINHOLE_CAMERA_YAML_H_
#define OBSLAM_CORE_SRC_PINHOLE_CAMERA_YAML_H_

// One pinhole camera's calibration from a YAML map, in the three forms of
// camera_calibration.h: an EuRoC sensor.yaml document, a Kalibr camchain
// entry, or a dataset.yaml inline block (EuRoC's keys, T_BS as 16 numbers,
// unknown keys refused). Throws YamlFieldError naming the line and field.

#include <string>

#include <yaml-cpp/yaml.h>

#include "obslam/core/pinhole_camera.h"
#include "yaml_fields.h"

namespace obslam::internal {

enum class CalibrationFormat { kEuroc, kKalibr, kInline };

PinholeCamera ParsePinholeCamera(const YamlFields& y, const YAML::Node& node, const std::string& path,
                                 CalibrationFormat format);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_PINHOLE_CAMERA_YAML_H_
