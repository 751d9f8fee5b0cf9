// Dataset folders: reading the files of a folder, and writing a folder so
// that no partial output is ever left in place.

#include "obslam/core/dataset_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <system_error>

#include <glog/logging.h>

#include "obslam/core/camera_calibration.h"
#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/landmarks_csv.h"
#include "obslam/core/observations_csv.h"
#include "obslam/core/position_fixes_csv.h"
#include "obslam/core/tracks_csv.h"
#include "obslam/core/tum_io.h"

namespace obslam {

namespace {

namespace fs = std::filesystem;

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
                       "observations.csv, or tracks.csv for a pinhole camera (and optionally "
                       "groundtruth.tum, groundtruth.csv, landmarks.csv and position_fixes.csv)");
}

bool IsPinhole(const DatasetConfig& config) { return config.camera.model == CameraModel::kPinhole; }

std::string Hz(double hz) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g Hz", hz);
  return text;
}

// A warning when imu.rate_hz and the log's median interval disagree.
void CheckImuRate(const DatasetConfig& config, const std::string& imu_path, const std::vector<ImuSample>& imu,
                  std::vector<std::string>* warnings) {
  const double median_s = ToSeconds(MedianInterval(imu));
  const double ratio = config.imu.rate_hz * median_s;
  if (std::abs(ratio - 1.0) <= kImuRateTolerance) return;
  char interval[32];
  std::snprintf(interval, sizeof(interval), "%.6g s", median_s);
  warnings->push_back((config.imu_rate_source.empty() ? std::string("dataset.yaml") : config.imu_rate_source) +
                      ": imu.rate_hz: " + Hz(config.imu.rate_hz) + ", but the median sample interval of " + imu_path +
                      " is " + interval + " (" + Hz(1.0 / median_s) +
                      "); they disagree by more than 1%: imu.rate_hz and the per-sample noise values describe the "
                      "log's rate, so check both");
}

// The estimators keyframe at the observation and position-fix times inside
// the IMU log, (t_first, t_last]: with none there they have nothing to
// estimate; the times outside are not used (a warning).
Status CheckTimesInsideImuLog(const Dataset& d, const std::string& observations_path, const std::string& fixes_path,
                              const std::string& imu_path, DatasetUse use, std::vector<std::string>* warnings) {
  const TimeNs first = d.imu.front().t_ns;
  const TimeNs last = d.imu.back().t_ns;
  std::size_t inside = 0;
  const auto count = [&](const auto& rows, const std::string& path, const char* what) {
    std::size_t outside = 0;
    for (const auto& row : rows) {
      if (row.t_ns > first && row.t_ns <= last) {
        ++inside;
      } else if (row.t_ns != first) {
        ++outside;
      }
    }
    if (outside > 0 && warnings != nullptr) {
      warnings->push_back(path + ": " + std::to_string(outside) + " of " + std::to_string(rows.size()) + " " + what +
                          " lie outside the time of " + imu_path + " and are not used");
    }
  };
  count(d.observations, observations_path, "observations");
  count(d.pixel_observations, observations_path, "pixel observations");
  count(d.position_fixes, fixes_path, "position fixes");
  if (use != DatasetUse::kEstimation || inside > 0) return Status::Ok();
  char span[96];
  std::snprintf(span, sizeof(span), "%.9g s to %.9g s", ToSeconds(first), ToSeconds(last));
  return Status::Error(observations_path + ": no observation (nor position fix) after the first sample of " +
                       imu_path + " and up to its last (" + span +
                       "); refine, ekf and gauge need measurements inside the IMU log");
}

}  // namespace

Status WriteDatasetFiles(const std::string& d, const Dataset& dataset) {
  Status s = WriteDatasetConfig(InDir(d, kDatasetConfigFile), dataset.config);
  if (s.ok()) s = WriteImuCsv(InDir(d, kImuFile), dataset.imu);
  if (s.ok() && IsPinhole(dataset.config)) {
    s = WriteTracksCsv(InDir(d, kTracksFile), dataset.pixel_observations);
    const std::vector<PinholeCamera>& cameras = dataset.config.camera.pinhole_cameras;
    for (std::size_t i = 0; i < cameras.size() && s.ok(); ++i) {
      s = WriteEurocCameraYaml(InDir(d, DatasetCameraFile(static_cast<int>(i)).c_str()), cameras[i],
                               dataset.config.camera.rate_hz);
    }
  } else if (s.ok()) {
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
  if (s.ok() && !dataset.position_fixes.empty()) {
    s = WritePositionFixesCsv(InDir(d, kPositionFixesFile), dataset.position_fixes);
  }
  return s;
}

StatusOr<Dataset> ReadDataset(const std::string& dir, std::vector<std::string>* warnings, DatasetUse use) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + ": not a directory");
  const std::string config_path = InDir(dir, kDatasetConfigFile);
  const std::string imu_path = InDir(dir, kImuFile);
  const std::string groundtruth_path = InDir(dir, kGroundTruthFile);
  const std::string states_path = InDir(dir, kGroundTruthStatesFile);
  const std::string landmarks_path = InDir(dir, kLandmarksFile);
  const std::string fixes_path = InDir(dir, kPositionFixesFile);
  for (const std::string& required : {config_path, imu_path}) {
    if (!Exists(required)) return Missing(required);
  }

  Dataset dataset;
  StatusOr<DatasetConfig> config = ReadDatasetConfig(config_path, use);
  if (!config.ok()) return config.status();
  dataset.config = std::move(config).value();
  const bool pinhole = IsPinhole(dataset.config);
  const std::string observations_path = InDir(dir, pinhole ? kTracksFile : kObservationsFile);
  if (!Exists(observations_path)) return Missing(observations_path);

  StatusOr<std::vector<ImuSample>> imu = ReadImuCsv(imu_path, warnings);
  if (!imu.ok()) return imu.status();
  dataset.imu = std::move(imu).value();
  if (warnings != nullptr) CheckImuRate(dataset.config, imu_path, dataset.imu, warnings);

  std::set<int> landmark_ids;
  if (Exists(landmarks_path)) {
    StatusOr<std::vector<LandmarkSpec>> landmarks = ReadLandmarksCsv(landmarks_path);
    if (!landmarks.ok()) return landmarks.status();
    dataset.landmarks = std::move(landmarks).value();
    for (const LandmarkSpec& lm : *dataset.landmarks) landmark_ids.insert(lm.id);
  }

  const std::set<int>* known_ids = dataset.landmarks ? &landmark_ids : nullptr;
  if (pinhole) {
    StatusOr<std::vector<PixelObservation>> tracks =
        ReadTracksCsv(observations_path, dataset.config.camera.pinhole_cameras, known_ids);
    if (!tracks.ok()) return tracks.status();
    dataset.pixel_observations = std::move(tracks).value();
  } else {
    StatusOr<std::vector<Observation>> observations =
        ReadObservationsCsv(observations_path, dataset.config.camera.model, known_ids);
    if (!observations.ok()) return observations.status();
    dataset.observations = std::move(observations).value();
  }
  if (use == DatasetUse::kEstimation && pinhole && dataset.pixel_observations.empty()) {
    return Status::Error(observations_path + ":1: no pixel observations after the header; refine needs tracks");
  }
  if (use == DatasetUse::kEstimation && !pinhole && dataset.observations.empty()) {
    return Status::Error(observations_path +
                         ":1: no observations after the header; refine, ekf and gauge need landmark observations");
  }

  if (Exists(fixes_path)) {
    StatusOr<std::vector<PositionFix>> fixes = ReadPositionFixesCsv(fixes_path);
    if (!fixes.ok()) return fixes.status();
    dataset.position_fixes = std::move(fixes).value();
  }
  if (Status s = CheckTimesInsideImuLog(dataset, observations_path, fixes_path, imu_path, use, warnings); !s.ok()) {
    return s;
  }
  if (Exists(groundtruth_path)) {
    StatusOr<std::vector<StampedPose>> groundtruth = ReadTum(groundtruth_path);
    if (!groundtruth.ok()) return groundtruth.status();
    dataset.groundtruth = std::move(groundtruth).value();
  }
  if (Exists(states_path)) {
    StatusOr<std::vector<GroundTruthState>> states = ReadEurocGroundTruth(states_path, warnings);
    if (!states.ok()) return states.status();
    dataset.groundtruth_states = std::move(states).value();
  }
  return dataset;
}

Status WriteDataset(OutputFolder* folder, const Dataset& dataset) {
  return folder->Commit([&dataset](const std::string& staging) { return WriteDatasetFiles(staging, dataset); });
}

Status WriteDataset(const std::string& dir, const Dataset& dataset) {
  OutputFolderOptions options;
  options.command = kDatasetCommand;
  return WriteOutputFolder(dir, options,
                           [&dataset](const std::string& staging) { return WriteDatasetFiles(staging, dataset); });
}

}  // namespace obslam
