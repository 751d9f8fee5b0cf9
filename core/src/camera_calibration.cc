#include "obslam/core/camera_calibration.h"

#include <algorithm>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/file_io.h"
#include "obslam/core/message_text.h"
#include "pinhole_camera_yaml.h"
#include "sensor_yaml.h"
#include "yaml_fields.h"

namespace obslam {

namespace internal {

namespace {

constexpr double kBottomRowTolerance = 1e-9;

std::vector<double> Numbers(const YamlFields& y, const YAML::Node& node, const std::string& path,
                            std::size_t count) {
  if (!node.IsSequence() || node.size() != count) {
    y.Fail(node, path,
           "expected a list of " + std::to_string(count) + " numbers" +
               (node.IsSequence() ? ", got " + std::to_string(node.size()) : std::string()));
  }
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) values[i] = y.Double(node[i], YamlFields::Index(path, i));
  return values;
}

// A 4x4 row-major transform [C r; 0 0 0 1].
Eigen::Matrix4d Transform(const YamlFields& y, const YAML::Node& at, const std::string& path,
                          const std::vector<double>& row_major) {
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = row_major[static_cast<std::size_t>(i)];
  if ((T.row(3) - Eigen::RowVector4d(0.0, 0.0, 0.0, 1.0)).norm() > kBottomRowTolerance) {
    y.Fail(at, path, "the bottom row of a 4x4 transform must be 0, 0, 0, 1");
  }
  return T;
}

Eigen::Matrix4d EurocTransform(const YamlFields& y, const YAML::Node& node, const std::string& path) {
  if (node.IsSequence()) return Transform(y, node, path, Numbers(y, node, path, 16));
  y.RequireMap(node, path);
  for (const char* key : {"rows", "cols"}) {
    const std::string key_path = YamlFields::Join(path, key);
    if (YamlFields::Has(node, key) && y.Int(node[key], key_path) != 4) {
      y.Fail(node[key], key_path, "a camera-to-body transform is 4x4");
    }
  }
  const std::string data_path = YamlFields::Join(path, "data");
  const YAML::Node data = y.Required(node, path, "data");
  return Transform(y, data, path, Numbers(y, data, data_path, 16));
}

Eigen::Matrix4d KalibrTransform(const YamlFields& y, const YAML::Node& node, const std::string& path) {
  y.RequireSequence(node, path);
  if (node.size() != 4) y.Fail(node, path, "expected 4 rows of 4 numbers");
  std::vector<double> row_major;
  for (std::size_t i = 0; i < 4; ++i) {
    const std::vector<double> row = Numbers(y, node[i], YamlFields::Index(path, i), 4);
    row_major.insert(row_major.end(), row.begin(), row.end());
  }
  return Transform(y, node, path, row_major);
}

}  // namespace

PinholeCamera ParsePinholeCamera(const YamlFields& y, const YAML::Node& node, const std::string& path,
                                 CalibrationFormat format) {
  y.RequireMap(node, path);
  if (format == CalibrationFormat::kInline) {
    y.CheckKeys(node, path,
                {"T_BS", "resolution", "intrinsics", "distortion_model", "distortion_coefficients"});
  }
  if (format == CalibrationFormat::kEuroc && YamlFields::Has(node, "sensor_type") &&
      y.String(node["sensor_type"], YamlFields::Join(path, "sensor_type")) != "camera") {
    y.Fail(node["sensor_type"], YamlFields::Join(path, "sensor_type"),
           "this is not a camera's sensor.yaml");
  }
  if (format != CalibrationFormat::kInline) {
    const std::string model_path = YamlFields::Join(path, "camera_model");
    const std::string model = y.String(y.Required(node, path, "camera_model"), model_path);
    if (model != "pinhole") {
      y.Fail(node["camera_model"], model_path,
             "only pinhole cameras are supported, got " + QuoteForMessage(model));
    }
  }

  const std::string intrinsics_path = YamlFields::Join(path, "intrinsics");
  const YAML::Node intrinsics_node = y.Required(node, path, "intrinsics");
  const std::vector<double> k = Numbers(y, intrinsics_node, intrinsics_path, 4);

  const std::string resolution_path = YamlFields::Join(path, "resolution");
  const YAML::Node resolution = y.Required(node, path, "resolution");
  if (!resolution.IsSequence() || resolution.size() != 2) {
    y.Fail(resolution, resolution_path, "expected [width, height]");
  }
  const int width = y.Int(resolution[0], YamlFields::Index(resolution_path, 0));
  const int height = y.Int(resolution[1], YamlFields::Index(resolution_path, 1));

  const std::string model_path = YamlFields::Join(path, "distortion_model");
  const YAML::Node model_node = y.Required(node, path, "distortion_model");
  DistortionModel model = DistortionModel::kNone;
  if (!FromString(y.String(model_node, model_path), &model)) {
    y.Fail(model_node, model_path,
           "unknown distortion model " + QuoteForMessage(model_node.Scalar()) +
               " (known: radial-tangential or radtan, equidistant, none)");
  }
  const char* coefficients_key =
      format == CalibrationFormat::kKalibr ? "distortion_coeffs" : "distortion_coefficients";
  const std::string coefficients_path = YamlFields::Join(path, coefficients_key);
  std::vector<double> coefficients;
  if (model != DistortionModel::kNone || YamlFields::Has(node, coefficients_key)) {
    const YAML::Node coefficients_node = y.Required(node, path, coefficients_key);
    y.RequireSequence(coefficients_node, coefficients_path);
    coefficients = Numbers(y, coefficients_node, coefficients_path, coefficients_node.size());
  }
  StatusOr<LensDistortion> distortion = LensDistortion::Create(model, coefficients);
  if (!distortion.ok()) y.Fail(node[coefficients_key], coefficients_path, distortion.status().message());

  Eigen::Matrix4d T_bc;
  std::string transform_path;
  YAML::Node transform_node;
  if (format == CalibrationFormat::kKalibr) {
    transform_path = YamlFields::Join(path, "T_cam_imu");
    if (!YamlFields::Has(node, "T_cam_imu")) {
      y.Fail(node, transform_path,
             "missing: a camera-only camchain does not say where the camera sits on the body; "
             "use the camchain-imucam.yaml of a camera-IMU calibration");
    }
    transform_node = node["T_cam_imu"];
    const Eigen::Matrix4d T_cb = KalibrTransform(y, transform_node, transform_path);
    T_bc.setIdentity();
    T_bc.topLeftCorner<3, 3>() = T_cb.topLeftCorner<3, 3>().transpose();
    T_bc.topRightCorner<3, 1>() = -T_cb.topLeftCorner<3, 3>().transpose() * T_cb.topRightCorner<3, 1>();
  } else {
    transform_path = YamlFields::Join(path, "T_BS");
    transform_node = y.Required(node, path, "T_BS");
    T_bc = EurocTransform(y, transform_node, transform_path);
    if (transform_node.IsMap()) transform_node = transform_node["data"];
  }

  StatusOr<PinholeCamera> camera = PinholeCamera::Create(
      {k[0], k[1], k[2], k[3]}, distortion.value(), width, height, T_bc.topLeftCorner<3, 3>(),
      T_bc.topRightCorner<3, 1>());
  if (!camera.ok()) {
    // The message is "FIELD: what is wrong".
    const std::string& message = camera.status().message();
    const std::string field = message.substr(0, message.find(':'));
    const YAML::Node& at = field == "intrinsics"   ? intrinsics_node
                           : field == "resolution" ? resolution
                                                   : transform_node;
    const std::string field_path = field == "intrinsics"   ? intrinsics_path
                                   : field == "resolution" ? resolution_path
                                                           : transform_path;
    y.Fail(at, field_path, message.substr(std::min(message.size(), field.size() + 2)));
  }
  return camera.value();
}

}  // namespace internal

namespace {

StatusOr<YAML::Node> LoadYamlFile(const std::string& path) {
  StatusOr<std::string> text = internal::ReadTextFile(path);
  if (!text.ok()) return text.status();
  return internal::ParseYaml(text.value(), path);
}

}  // namespace

StatusOr<PinholeCamera> ReadEurocCameraYaml(const std::string& path) {
  StatusOr<YAML::Node> root = LoadYamlFile(path);
  if (!root.ok()) return root.status();
  const internal::YamlFields fields(path);
  try {
    return internal::ParsePinholeCamera(fields, root.value(), "",
                                        internal::CalibrationFormat::kEuroc);
  } catch (const internal::YamlFieldError& e) {
    return Status::Error(e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": " + e.what());
  }
}

StatusOr<PinholeCamera> ReadKalibrCamera(const std::string& path, const std::string& camera) {
  StatusOr<YAML::Node> root = LoadYamlFile(path);
  if (!root.ok()) return root.status();
  const internal::YamlFields fields(path);
  try {
    fields.RequireMap(root.value(), "");
    if (!internal::YamlFields::Has(root.value(), camera.c_str())) {
      fields.Fail(root.value(), "", "no camera " + QuoteForMessage(camera) + " in this camchain");
    }
    return internal::ParsePinholeCamera(fields, root.value()[camera], camera,
                                        internal::CalibrationFormat::kKalibr);
  } catch (const internal::YamlFieldError& e) {
    return Status::Error(e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(path + ": " + e.what());
  }
}

Status WriteEurocCameraYaml(const std::string& path, const PinholeCamera& camera, double rate_hz) {
  using internal::YamlNumber;
  std::string text = "%YAML:1.0\nsensor_type: camera\ncomment: written by obslam\n";
  text += "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double value = i == 3 ? (j == 3 ? 1.0 : 0.0)
                           : j < 3 ? camera.C_bc()(i, j)
                                   : camera.r_b()[i];
      text += YamlNumber(value) + (i == 3 && j == 3 ? "]\n" : ", ");
    }
  }
  text += "rate_hz: " + YamlNumber(rate_hz) + "\n";
  text += "resolution: [" + std::to_string(camera.width()) + ", " +
          std::to_string(camera.height()) + "]\n";
  const PinholeIntrinsics& k = camera.intrinsics();
  text += "camera_model: pinhole\nintrinsics: [" + YamlNumber(k.fu) + ", " + YamlNumber(k.fv) +
          ", " + YamlNumber(k.cu) + ", " + YamlNumber(k.cv) + "]  # fu, fv, cu, cv [px]\n";
  const LensDistortion& distortion = camera.distortion();
  text += "distortion_model: " + ToString(distortion.model()) + "\ndistortion_coefficients: [";
  for (int i = 0; i < CoefficientCount(distortion.model()); ++i) {
    text += (i > 0 ? ", " : "") + YamlNumber(distortion.coefficients()[static_cast<std::size_t>(i)]);
  }
  text += "]\n";
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
