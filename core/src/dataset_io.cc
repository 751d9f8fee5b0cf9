// Dataset folders: reading the files of a folder, and writing a folder so
// that no partial output is ever left in place.

#include "obslam/core/dataset_io.h"

#include <filesystem>
#include <random>
#include <set>
#include <system_error>

#include <glog/logging.h>

#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/file_io.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/landmarks_csv.h"
#include "obslam/core/observations_csv.h"
#include "obslam/core/tum_io.h"

namespace obslam {

namespace {

namespace fs = std::filesystem;

// Attempts at finding an unused name for a temporary sibling directory.
constexpr int kMaxNameAttempts = 16;

std::string InDir(const std::string& dir, const char* name) {
  return (fs::path(dir) / name).string();
}

bool Exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

Status Missing(const std::string& path) {
  return Status::Error(path +
                       ": missing; a dataset folder holds dataset.yaml, imu.csv and "
                       "observations.csv (and optionally groundtruth.tum, groundtruth.csv and "
                       "landmarks.csv)");
}

// An unused path next to `target`: ".NAME<tag>NUMBER".
fs::path UnusedSibling(const fs::path& target, const std::string& tag) {
  std::random_device rd;
  fs::path candidate;
  for (int attempt = 0; attempt < kMaxNameAttempts; ++attempt) {
    candidate =
        target.parent_path() / ("." + target.filename().string() + tag + std::to_string(rd()));
    std::error_code ec;
    if (!fs::exists(candidate, ec) && !ec) break;
  }
  return candidate;
}

Status WriteFiles(const fs::path& dir, const Dataset& dataset) {
  const std::string d = dir.string();
  Status s = WriteDatasetConfig(InDir(d, kDatasetConfigFile), dataset.config);
  if (s.ok()) s = WriteImuCsv(InDir(d, kImuFile), dataset.imu);
  if (s.ok()) {
    s = WriteObservationsCsv(InDir(d, kObservationsFile), dataset.config.camera.model,
                             dataset.observations);
  }
  if (s.ok() && dataset.groundtruth) s = WriteTum(InDir(d, kGroundTruthFile), *dataset.groundtruth);
  if (s.ok() && dataset.groundtruth_states) {
    s = WriteEurocGroundTruth(InDir(d, kGroundTruthStatesFile), *dataset.groundtruth_states);
  }
  if (s.ok() && dataset.landmarks) {
    s = WriteLandmarksCsv(InDir(d, kLandmarksFile), *dataset.landmarks);
  }
  return s;
}

// Whether an existing `target` may be replaced: an empty directory or a
// dataset folder. Returns an error saying why not otherwise.
Status CheckReplaceable(const fs::path& target, const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(target, ec)) return Status::Ok();
  if (!fs::is_directory(target, ec)) return Status::Error(dir + ": exists and is not a directory");
  if (fs::is_empty(target, ec) || fs::exists(target / kDatasetConfigFile, ec)) return Status::Ok();
  return Status::Error(dir + ": exists and is not a dataset folder (no " +
                       std::string(kDatasetConfigFile) + "); not replacing it");
}

}  // namespace

StatusOr<Dataset> ReadDataset(const std::string& dir, std::vector<std::string>* warnings) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + ": not a directory");
  const std::string config_path = InDir(dir, kDatasetConfigFile);
  const std::string imu_path = InDir(dir, kImuFile);
  const std::string observations_path = InDir(dir, kObservationsFile);
  const std::string groundtruth_path = InDir(dir, kGroundTruthFile);
  const std::string states_path = InDir(dir, kGroundTruthStatesFile);
  const std::string landmarks_path = InDir(dir, kLandmarksFile);
  for (const std::string& required : {config_path, imu_path, observations_path}) {
    if (!Exists(required)) return Missing(required);
  }

  Dataset dataset;
  StatusOr<DatasetConfig> config = ReadDatasetConfig(config_path);
  if (!config.ok()) return config.status();
  dataset.config = std::move(config).value();

  StatusOr<std::vector<ImuSample>> imu = ReadImuCsv(imu_path, warnings);
  if (!imu.ok()) return imu.status();
  dataset.imu = std::move(imu).value();

  std::set<int> landmark_ids;
  if (Exists(landmarks_path)) {
    StatusOr<std::vector<LandmarkSpec>> landmarks = ReadLandmarksCsv(landmarks_path);
    if (!landmarks.ok()) return landmarks.status();
    dataset.landmarks = std::move(landmarks).value();
    for (const LandmarkSpec& lm : *dataset.landmarks) landmark_ids.insert(lm.id);
  }

  StatusOr<std::vector<Observation>> observations = ReadObservationsCsv(
      observations_path, dataset.config.camera.model, dataset.landmarks ? &landmark_ids : nullptr);
  if (!observations.ok()) return observations.status();
  dataset.observations = std::move(observations).value();

  if (Exists(groundtruth_path)) {
    StatusOr<std::vector<StampedPose>> groundtruth = ReadTum(groundtruth_path);
    if (!groundtruth.ok()) return groundtruth.status();
    dataset.groundtruth = std::move(groundtruth).value();
  }
  if (Exists(states_path)) {
    StatusOr<std::vector<GroundTruthState>> states = ReadEurocGroundTruth(states_path);
    if (!states.ok()) return states.status();
    dataset.groundtruth_states = std::move(states).value();
  }
  return dataset;
}

Status WriteDataset(const std::string& dir, const Dataset& dataset) {
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec).lexically_normal();
  if (!ec && !target.has_filename()) target = target.parent_path();  // "out/" -> "out"
  if (ec || target.filename().empty() || target.filename() == "..") {
    return Status::Error(dir + ": not a usable folder path");
  }
  Status status = EnsureDirectory(target.parent_path().string());
  if (!status.ok()) return status;
  status = CheckReplaceable(target, dir);
  if (!status.ok()) return status;

  const fs::path staging = UnusedSibling(target, ".tmp-");
  if (!fs::create_directory(staging, ec)) {
    return Status::Error(dir + ": cannot create the temporary folder " + staging.string() +
                         (ec ? ": " + ec.message() : ""));
  }
  status = WriteFiles(staging, dataset);
  if (!status.ok()) {
    fs::remove_all(staging, ec);
    return Status::Error(dir + ": not written: " + status.message());
  }

  const bool replacing = fs::exists(target, ec);
  const fs::path old = replacing ? UnusedSibling(target, ".old-") : fs::path();
  if (replacing) {
    fs::rename(target, old, ec);
    if (ec) {
      const std::string reason = ec.message();
      fs::remove_all(staging, ec);
      return Status::Error(dir + ": cannot move the existing folder aside: " + reason);
    }
  }
  fs::rename(staging, target, ec);
  if (ec) {
    const std::string reason = ec.message();
    if (replacing) fs::rename(old, target, ec);
    fs::remove_all(staging, ec);
    return Status::Error(dir + ": cannot move the new folder into place: " + reason);
  }
  if (replacing) {
    fs::remove_all(old, ec);
    LOG_IF(WARNING, ec) << "could not delete the replaced dataset folder " << old << ": "
                        << ec.message();
  }
  return Status::Ok();
}

}  // namespace obslam
