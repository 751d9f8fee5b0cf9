#include "obslam/core/landmarks_csv.h"

#include <unordered_map>

#include "csv_reader.h"
#include "obslam/core/file_io.h"

namespace obslam {

namespace {

using internal::CsvReader;

constexpr std::size_t kBytesPerLine = 80;

enum Column : std::size_t { kId, kX, kY, kZ, kKnown };

const std::vector<std::string>& Columns() {
  static const std::vector<std::string> kColumns = {"id", "x [m]", "y [m]", "z [m]", "known"};
  return kColumns;
}

std::vector<LandmarkSpec> Read(const std::string& path) {
  CsvReader csv(path, internal::FieldSeparator::kComma, Columns());
  csv.ReadHeader();
  std::vector<LandmarkSpec> landmarks;
  landmarks.reserve(csv.RowsToReserve());
  std::unordered_map<int, std::int64_t> line_of_id;
  while (csv.NextRow()) {
    LandmarkSpec lm;
    lm.id = csv.Int(kId);
    if (lm.id < 0) csv.FailColumn(kId, "landmark ids must not be negative");
    const auto [it, inserted] = line_of_id.try_emplace(lm.id, csv.line());
    if (!inserted) {
      csv.FailColumn(kId, "duplicate landmark id " + std::to_string(lm.id) + " (first on line " +
                              std::to_string(it->second) + ")");
    }
    for (int i = 0; i < 3; ++i) lm.m_n[i] = csv.DoubleIn(kX + i, plausible::kPosition);
    const std::string_view known = csv.Field(kKnown);
    if (known != "0" && known != "1") {
      csv.FailColumn(kKnown, "expected 0 or 1, got " + CsvReader::Quote(known));
    }
    lm.known = known == "1";
    landmarks.push_back(lm);
  }
  return landmarks;
}

}  // namespace

StatusOr<std::vector<LandmarkSpec>> ReadLandmarksCsv(const std::string& path) {
  try {
    return Read(path);
  } catch (const internal::CsvError& e) {
    return Status::Error(e.what());
  }
}

Status WriteLandmarksCsv(const std::string& path, const std::vector<LandmarkSpec>& landmarks) {
  std::string text;
  text.reserve((landmarks.size() + 1) * kBytesPerLine);
  internal::AppendHeader(Columns(), ",", &text);
  for (const LandmarkSpec& lm : landmarks) {
    internal::AppendInteger(lm.id, &text);
    for (int i = 0; i < 3; ++i) {
      text.push_back(',');
      internal::AppendNumber(lm.m_n[i], &text);
    }
    text.append(lm.known ? ",1\n" : ",0\n");
  }
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
