// dataset.yaml: parsing and emitting (dataset_io.h documents the keys).

#include "obslam/core/dataset_io.h"

#include "obslam/core/file_io.h"
#include "sensor_yaml.h"
#include "yaml_fields.h"

namespace obslam {

namespace {

using internal::YamlFields;

constexpr char kPreamble[] =
    "# obslam dataset configuration (dataset.yaml): the gravity, the IMU and camera\n"
    "# models the estimators assume for imu.csv and observations.csv in this folder,\n"
    "# and the estimate of the state at the first IMU sample with its prior.\n"
    "# Units: m, s, rad; keys ending in _deg are degrees, in _deg_s degrees per\n"
    "# second; *_noise are per-sample standard deviations (1 sigma) at the sensor's\n"
    "# rate; *_var are variances. Frames: nav ENU (z up), body FLU.\n";

ImuBiases ParseBiases(const YamlFields& y, const YAML::Node& node) {
  y.CheckKeys(node, "biases", {"accel", "gyro_deg_s"});
  ImuBiases b;
  if (YamlFields::Has(node, "accel")) b.accel = y.Vector3(node["accel"], "biases.accel");
  if (YamlFields::Has(node, "gyro_deg_s")) {
    b.gyro = y.Vector3(node["gyro_deg_s"], "biases.gyro_deg_s") * kDegToRad;
  }
  return b;
}

DatasetConfig Parse(const YamlFields& y, const YAML::Node& root) {
  y.CheckKeys(root, "",
              {"gravity", "imu", "camera", "initial", "prior", "landmark_prior_var", "biases"});
  DatasetConfig c;
  if (YamlFields::Has(root, "gravity")) c.gravity = y.Positive(root["gravity"], "gravity");
  c.initial = internal::ParseInitial(y, y.Required(root, "", "initial"));
  c.imu = internal::ParseImu(y, y.Required(root, "", "imu"), /*with_true_biases=*/false);
  c.camera = internal::ParseCamera(y, y.Required(root, "", "camera"));
  if (YamlFields::Has(root, "prior")) c.prior = internal::ParsePrior(y, root["prior"]);
  if (YamlFields::Has(root, "landmark_prior_var")) {
    c.landmark_prior_var = y.Positive(root["landmark_prior_var"], "landmark_prior_var");
  }
  if (YamlFields::Has(root, "biases")) c.biases = ParseBiases(y, root["biases"]);
  return c;
}

}  // namespace

StatusOr<DatasetConfig> ParseDatasetConfig(const std::string& yaml_text,
                                           const std::string& source) {
  StatusOr<YAML::Node> root = internal::ParseYaml(yaml_text, source);
  if (!root.ok()) return root.status();
  const YamlFields fields(source);
  try {
    if (!root.value().IsMap()) fields.Fail(root.value(), "", "expected a map of dataset keys");
    return Parse(fields, root.value());
  } catch (const internal::YamlFieldError& e) {
    return Status::Error(e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": " + e.what());
  }
}

StatusOr<DatasetConfig> ReadDatasetConfig(const std::string& path) {
  StatusOr<std::string> text = internal::ReadTextFile(path);
  if (!text.ok()) return text.status();
  return ParseDatasetConfig(text.value(), path);
}

std::string DatasetConfigYaml(const DatasetConfig& config) {
  std::string text = kPreamble;
  text += "gravity: " + internal::YamlNumber(config.gravity) + "  # [m/s^2]\n";
  internal::EmitInitial(config.initial, &text);
  internal::EmitImu(config.imu, /*with_true_biases=*/false, &text);
  internal::EmitCamera(config.camera, &text);
  if (config.prior) internal::EmitPrior(*config.prior, &text);
  if (config.landmark_prior_var) {
    text +=
        "landmark_prior_var: " + internal::YamlNumber(*config.landmark_prior_var) + "  # [m^2]\n";
  }
  if (config.biases) {
    text += "biases:  # initial bias estimate\n";
    text += "  accel: " + internal::YamlVector(config.biases->accel) + "  # [m/s^2]\n";
    text += "  gyro_deg_s: " + internal::YamlDegreesVector(config.biases->gyro) + "  # [deg/s]\n";
  }
  return text;
}

Status WriteDatasetConfig(const std::string& path, const DatasetConfig& config) {
  return WriteFileAtomically(path, DatasetConfigYaml(config));
}

}  // namespace obslam
