#include "obslam/core/position_fixes_csv.h"

#include "csv_reader.h"
#include "obslam/core/file_io.h"

namespace obslam {

namespace {

using internal::CsvReader;

constexpr std::size_t kBytesPerLine = 96;

enum Column : std::size_t { kTime, kX, kY, kZ, kSigma };

const std::vector<std::string>& Columns() {
  static const std::vector<std::string> kColumns = {"timestamp [ns]", "x [m]", "y [m]", "z [m]",
                                                    "sigma [m]"};
  return kColumns;
}

std::vector<PositionFix> Read(const std::string& path) {
  CsvReader csv(path, internal::FieldSeparator::kComma, Columns());
  csv.ReadHeader();
  std::vector<PositionFix> fixes;
  fixes.reserve(csv.RowsToReserve());
  std::int64_t previous_line = 0;
  while (csv.NextRow()) {
    PositionFix f;
    f.t_ns = csv.Timestamp(kTime);
    if (!fixes.empty() && f.t_ns <= fixes.back().t_ns) {
      csv.FailColumn(kTime, std::string(f.t_ns == fixes.back().t_ns ? "duplicates" : "is before") +
                                " the timestamp on line " + std::to_string(previous_line) +
                                "; timestamps must be strictly increasing");
    }
    for (int i = 0; i < 3; ++i) f.p_n[i] = csv.DoubleIn(kX + i, plausible::kPosition);
    f.sigma = csv.Double(kSigma);
    if (!(f.sigma > 0.0)) csv.FailColumn(kSigma, "must be > 0, got " + CsvReader::Quote(csv.Field(kSigma)));
    if (!plausible::kPositionSigma.Contains(f.sigma)) csv.FailColumn(kSigma, plausible::kPositionSigma.Outside(f.sigma));
    fixes.push_back(f);
    previous_line = csv.line();
  }
  return fixes;
}

}  // namespace

StatusOr<std::vector<PositionFix>> ReadPositionFixesCsv(const std::string& path) {
  try {
    return Read(path);
  } catch (const internal::CsvError& e) {
    return Status::Error(e.what());
  }
}

Status WritePositionFixesCsv(const std::string& path, const std::vector<PositionFix>& fixes) {
  std::string text;
  text.reserve((fixes.size() + 1) * kBytesPerLine);
  internal::AppendHeader(Columns(), ",", &text);
  for (const PositionFix& f : fixes) {
    internal::AppendInteger(f.t_ns, &text);
    for (int i = 0; i < 3; ++i) {
      text.push_back(',');
      internal::AppendNumber(f.p_n[i], &text);
    }
    text.push_back(',');
    internal::AppendNumber(f.sigma, &text);
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
