#include "obslam/core/observations_csv.h"

#include <unordered_map>
#include <utility>

#include "csv_reader.h"
#include "obslam/core/file_io.h"

namespace obslam {

namespace {

using internal::CsvReader;

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kBytesPerLine = 96;

enum Column : std::size_t { kTime, kLandmarkId, kZ0, kZ1, kZ2 };

const std::vector<std::string>& Columns(CameraModel model) {
  static const std::vector<std::string> kRelativePosition = {"timestamp [ns]", "landmark_id",
                                                             "x [m]", "y [m]", "z [m]"};
  static const std::vector<std::string> kRangeBearingElevation = {
      "timestamp [ns]", "landmark_id", "range [m]", "bearing [rad]", "elevation [rad]"};
  return model == CameraModel::kRelativePosition ? kRelativePosition : kRangeBearingElevation;
}

CameraModel Other(CameraModel model) {
  return model == CameraModel::kRelativePosition ? CameraModel::kRangeBearingElevation
                                                 : CameraModel::kRelativePosition;
}

void CheckRanges(const CsvReader& csv, CameraModel model, const Eigen::Vector3d& z) {
  if (model != CameraModel::kRangeBearingElevation) {
    for (int i = 0; i < 3; ++i) {
      if (!plausible::kPosition.Contains(z[i])) csv.FailColumn(kZ0 + i, plausible::kPosition.Outside(z[i]));
    }
    return;
  }
  if (z[0] < 0.0) {
    csv.FailColumn(kZ0, "range must not be negative, got " + CsvReader::Quote(csv.Field(kZ0)));
  }
  if (!plausible::kRange.Contains(z[0])) csv.FailColumn(kZ0, plausible::kRange.Outside(z[0]));
  if (z[1] < -kPi || z[1] > kPi) {
    csv.FailColumn(kZ1, "bearing must be in [-pi, pi], got " + CsvReader::Quote(csv.Field(kZ1)));
  }
  if (z[2] < -kPi / 2.0 || z[2] > kPi / 2.0) {
    csv.FailColumn(kZ2,
                   "elevation must be in [-pi/2, pi/2], got " + CsvReader::Quote(csv.Field(kZ2)));
  }
}

std::vector<Observation> Read(const std::string& path, CameraModel model,
                              const std::set<int>* known_landmark_ids) {
  CsvReader csv(path, internal::FieldSeparator::kComma, Columns(model));
  if (csv.FirstLineIsHeader(Columns(Other(model)))) {
    throw internal::CsvError(path + ":1: the header is that of " + ToString(Other(model)) +
                             " observations, but the camera model is " + ToString(model) +
                             " (expected '#" + Columns(model)[0] + "," + Columns(model)[1] + "," +
                             Columns(model)[2] + ",...')");
  }
  csv.ReadHeader();
  std::vector<Observation> observations;
  observations.reserve(csv.RowsToReserve());
  // Per landmark id: the time and line of its latest observation.
  std::unordered_map<int, std::pair<TimeNs, std::int64_t>> latest;
  std::int64_t previous_line = 0;
  while (csv.NextRow()) {
    Observation o;
    o.t_ns = csv.Timestamp(kTime);
    if (!observations.empty() && o.t_ns < observations.back().t_ns) {
      csv.FailColumn(kTime, "is before the timestamp on line " + std::to_string(previous_line) +
                                "; rows must be in time order");
    }
    o.landmark_id = csv.Int(kLandmarkId);
    if (o.landmark_id < 0) csv.FailColumn(kLandmarkId, "landmark ids must not be negative");
    if (known_landmark_ids != nullptr && known_landmark_ids->count(o.landmark_id) == 0) {
      csv.FailColumn(kLandmarkId, "unknown landmark id " + std::to_string(o.landmark_id) +
                                      " (not in the landmark list)");
    }
    const auto [it, inserted] = latest.try_emplace(o.landmark_id, o.t_ns, csv.line());
    if (!inserted) {
      if (it->second.first == o.t_ns) {
        csv.FailColumn(kLandmarkId, "landmark " + std::to_string(o.landmark_id) +
                                        " is already observed at this time on line " +
                                        std::to_string(it->second.second));
      }
      it->second = {o.t_ns, csv.line()};
    }
    o.z = {csv.Double(kZ0), csv.Double(kZ1), csv.Double(kZ2)};
    CheckRanges(csv, model, o.z);
    observations.push_back(o);
    previous_line = csv.line();
  }
  return observations;
}

}  // namespace

StatusOr<std::vector<Observation>> ReadObservationsCsv(const std::string& path, CameraModel model,
                                                       const std::set<int>* known_landmark_ids) {
  try {
    return Read(path, model, known_landmark_ids);
  } catch (const internal::CsvError& e) {
    return Status::Error(e.what());
  }
}

Status WriteObservationsCsv(const std::string& path, CameraModel model,
                            const std::vector<Observation>& observations) {
  std::string text;
  text.reserve((observations.size() + 1) * kBytesPerLine);
  internal::AppendHeader(Columns(model), ",", &text);
  for (const Observation& o : observations) {
    internal::AppendInteger(o.t_ns, &text);
    text.push_back(',');
    internal::AppendInteger(o.landmark_id, &text);
    for (int i = 0; i < 3; ++i) {
      text.push_back(',');
      internal::AppendNumber(o.z[i], &text);
    }
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
