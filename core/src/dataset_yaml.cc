// dataset.yaml: parsing and emitting (dataset_io.h documents the keys).

#include "obslam/core/dataset_io.h"

#include <filesystem>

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
  if (YamlFields::Has(node, "accel")) b.accel = y.Vector3InRange(node["accel"], "biases.accel", plausible::kAccelBias);
  if (YamlFields::Has(node, "gyro_deg_s")) {
    b.gyro = y.Vector3InRange(node["gyro_deg_s"], "biases.gyro_deg_s", plausible::kGyroBiasDeg) * kDegToRad;
  }
  return b;
}

std::string Location(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return source;
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

DatasetConfig Parse(const YamlFields& y, const YAML::Node& root, const std::string& source, DatasetUse use) {
  const internal::NoiseUse noise =
      use == DatasetUse::kEstimation ? internal::NoiseUse::kEstimation : internal::NoiseUse::kSimulation;
  y.CheckKeys(root, "",
              {"gravity", "imu", "camera", "initial", "prior", "landmark_prior_var", "biases", "bias_prior"});
  DatasetConfig c;
  if (YamlFields::Has(root, "gravity")) c.gravity = y.InRange(root["gravity"], "gravity", plausible::kGravity);
  c.initial = internal::ParseInitial(y, y.Required(root, "", "initial"));
  const YAML::Node imu = y.Required(root, "", "imu");
  c.imu = internal::ParseImu(y, imu, /*with_true_biases=*/false, noise);
  c.imu_rate_source = Location(source, imu["rate_hz"]);
  c.camera = internal::ParseCamera(y, y.Required(root, "", "camera"), noise,
                                   std::filesystem::path(source).parent_path().string());
  if (YamlFields::Has(root, "prior")) c.prior = internal::ParsePrior(y, root["prior"]);
  if (YamlFields::Has(root, "landmark_prior_var")) {
    c.landmark_prior_var = y.InRange(root["landmark_prior_var"], "landmark_prior_var", plausible::kLandmarkPriorVar);
  }
  if (YamlFields::Has(root, "biases")) c.biases = ParseBiases(y, root["biases"]);
  if (YamlFields::Has(root, "bias_prior")) c.bias_prior = internal::ParseBiasPrior(y, root["bias_prior"]);
  return c;
}

}  // namespace

StatusOr<DatasetConfig> ParseDatasetConfig(const std::string& yaml_text, const std::string& source,
                                           DatasetUse use) {
  StatusOr<YAML::Node> root = internal::ParseYaml(yaml_text, source);
  if (!root.ok()) return root.status();
  const YamlFields fields(source);
  try {
    if (!root.value().IsMap()) fields.Fail(root.value(), "", "expected a map of dataset keys");
    return Parse(fields, root.value(), source, use);
  } catch (const internal::YamlFieldError& e) {
    return Status::Error(e.what());
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": " + e.what());
  }
}

StatusOr<DatasetConfig> ReadDatasetConfig(const std::string& path, DatasetUse use) {
  StatusOr<std::string> text = internal::ReadTextFile(path);
  if (!text.ok()) return text.status();
  return ParseDatasetConfig(text.value(), path, use);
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
  if (config.bias_prior) internal::EmitBiasPrior(*config.bias_prior, &text);
  return text;
}

Status WriteDatasetConfig(const std::string& path, const DatasetConfig& config) {
  return WriteFileAtomically(path, DatasetConfigYaml(config));
}

}  // namespace obslam
