#include "obslam/core/tracks_csv.h"

#include <cstdint>
#include <unordered_map>
#include <utility>

#include "csv_reader.h"
#include "obslam/core/file_io.h"

namespace obslam {

namespace {

using internal::CsvReader;

constexpr std::size_t kBytesPerLine = 64;

enum Column : std::size_t { kTime, kCamera, kTrackId, kU, kV };

const std::vector<std::string>& Columns() {
  static const std::vector<std::string> kColumns = {"timestamp [ns]", "camera", "track_id",
                                                    "u [px]", "v [px]"};
  return kColumns;
}

std::string ImageSize(const PinholeCamera& camera) {
  return std::to_string(camera.width()) + " x " + std::to_string(camera.height()) + " px";
}

std::vector<PixelObservation> Read(const std::string& path, const std::vector<PinholeCamera>& cameras,
                                   const std::set<int>* known_track_ids) {
  CsvReader csv(path, internal::FieldSeparator::kComma, Columns());
  csv.ReadHeader();
  std::vector<PixelObservation> observations;
  observations.reserve(csv.RowsToReserve());
  // Per (camera, track id): the time and line of its latest observation.
  std::unordered_map<std::uint64_t, std::pair<TimeNs, std::int64_t>> latest;
  std::int64_t previous_line = 0;
  while (csv.NextRow()) {
    PixelObservation o;
    o.t_ns = csv.Timestamp(kTime);
    if (!observations.empty() && o.t_ns < observations.back().t_ns) {
      csv.FailColumn(kTime, "is before the timestamp on line " + std::to_string(previous_line) +
                                "; rows must be in time order");
    }
    o.camera = csv.Int(kCamera);
    if (o.camera < 0 || o.camera >= static_cast<int>(cameras.size())) {
      csv.FailColumn(kCamera, "camera " + std::to_string(o.camera) + " is not one of the " +
                                  std::to_string(cameras.size()) +
                                  " cameras of dataset.yaml (indices from 0)");
    }
    o.track_id = csv.Int(kTrackId);
    if (o.track_id < 0) csv.FailColumn(kTrackId, "track ids must not be negative");
    if (known_track_ids != nullptr && known_track_ids->count(o.track_id) == 0) {
      csv.FailColumn(kTrackId, "unknown track id " + std::to_string(o.track_id) +
                                   " (not in the landmark list)");
    }
    const std::uint64_t key = (static_cast<std::uint64_t>(o.camera) << 32) |
                              static_cast<std::uint32_t>(o.track_id);
    const auto [it, inserted] = latest.try_emplace(key, o.t_ns, csv.line());
    if (!inserted) {
      if (it->second.first == o.t_ns) {
        csv.FailColumn(kTrackId, "track " + std::to_string(o.track_id) +
                                     " is already seen by this camera at this time on line " +
                                     std::to_string(it->second.second));
      }
      it->second = {o.t_ns, csv.line()};
    }
    o.uv = {csv.Double(kU), csv.Double(kV)};
    const PinholeCamera& camera = cameras[static_cast<std::size_t>(o.camera)];
    if (!(o.uv.x() >= -0.5 && o.uv.x() < camera.width() - 0.5)) {
      csv.FailColumn(kU, CsvReader::Quote(csv.Field(kU)) + " is outside the image of camera " +
                             std::to_string(o.camera) + " (" + ImageSize(camera) + ")");
    }
    if (!(o.uv.y() >= -0.5 && o.uv.y() < camera.height() - 0.5)) {
      csv.FailColumn(kV, CsvReader::Quote(csv.Field(kV)) + " is outside the image of camera " +
                             std::to_string(o.camera) + " (" + ImageSize(camera) + ")");
    }
    observations.push_back(o);
    previous_line = csv.line();
  }
  return observations;
}

}  // namespace

StatusOr<std::vector<PixelObservation>> ReadTracksCsv(const std::string& path,
                                                      const std::vector<PinholeCamera>& cameras,
                                                      const std::set<int>* known_track_ids) {
  try {
    return Read(path, cameras, known_track_ids);
  } catch (const internal::CsvError& e) {
    return Status::Error(e.what());
  }
}

Status WriteTracksCsv(const std::string& path, const std::vector<PixelObservation>& observations) {
  std::string text;
  text.reserve((observations.size() + 1) * kBytesPerLine);
  internal::AppendHeader(Columns(), ",", &text);
  for (const PixelObservation& o : observations) {
    internal::AppendInteger(o.t_ns, &text);
    text.push_back(',');
    internal::AppendInteger(o.camera, &text);
    text.push_back(',');
    internal::AppendInteger(o.track_id, &text);
    for (int i = 0; i < 2; ++i) {
      text.push_back(',');
      internal::AppendNumber(o.uv[i], &text);
    }
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
