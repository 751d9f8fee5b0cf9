#include "obslam/core/imu_csv.h"

#include <algorithm>
#include <cstdint>

#include "csv_header.h"
#include "csv_reader.h"
#include "obslam/core/file_io.h"

namespace obslam {

namespace {

using internal::CsvReader;

constexpr std::size_t kMaxGapWarnings = 10;
constexpr std::size_t kMinSamples = 2;
// Characters per written line, for reserving the output buffer.
constexpr std::size_t kBytesPerLine = 128;

enum Column : std::size_t { kTime, kOmegaX, kOmegaY, kOmegaZ, kForceX, kForceY, kForceZ };

const std::vector<std::string>& Columns() {
  static const std::vector<std::string> kColumns = {
      "timestamp [ns]",    "w_RS_S_x [rad s^-1]", "w_RS_S_y [rad s^-1]", "w_RS_S_z [rad s^-1]",
      "a_RS_S_x [m s^-2]", "a_RS_S_y [m s^-2]",   "a_RS_S_z [m s^-2]"};
  return kColumns;
}

// The header names other tools write for these columns (csv_header.h).
const std::vector<internal::ColumnNames>& HeaderVariants() {
  using internal::Spellings;
  const std::vector<std::string> gyro = {"wrss", "w", "omega", "gyro", "gyr", "g", "angularvelocity", "angvel", "wm"};
  const std::vector<std::string> accel = {"arss", "a", "alpha", "acc", "accel", "am", "linearacceleration", "linacc"};
  const std::vector<std::string> rate = {"rad/s", "rads^-1"};
  const std::vector<std::string> force = {"m/s^2", "ms^-2", "m/s2"};
  static const std::vector<internal::ColumnNames> kVariants = {
      {"the timestamp", {"timestamp", "time", "t", "stamp", "ts"}, {"ns"}},
      {"the angular rate x", Spellings(gyro, "x"), rate},
      {"the angular rate y", Spellings(gyro, "y"), rate},
      {"the angular rate z", Spellings(gyro, "z"), rate},
      {"the specific force x", Spellings(accel, "x"), force},
      {"the specific force y", Spellings(accel, "y"), force},
      {"the specific force z", Spellings(accel, "z"), force}};
  return kVariants;
}

std::string Seconds(std::uint64_t ns) {
  return internal::NumberText(static_cast<double>(ns) /
                              static_cast<double>(kNanosecondsPerSecond)) +
         " s";
}

// Warnings for intervals longer than kImuGapFactor times the median.
void ReportGaps(const std::string& path, const std::vector<ImuSample>& samples,
                const std::vector<std::int64_t>& lines, std::vector<std::string>* warnings) {
  const double median = static_cast<double>(MedianInterval(samples));
  std::size_t gaps = 0;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const auto interval = static_cast<std::uint64_t>(samples[k + 1].t_ns - samples[k].t_ns);
    if (!(static_cast<double>(interval) > kImuGapFactor * median)) continue;
    if (++gaps > kMaxGapWarnings) continue;
    warnings->push_back(path + ":" + std::to_string(lines[k + 1]) + ": gap of " +
                        Seconds(interval) + " since the sample on line " +
                        std::to_string(lines[k]) + " (median interval " +
                        Seconds(static_cast<std::uint64_t>(median)) + ")");
  }
  if (gaps > kMaxGapWarnings) {
    warnings->push_back(path + ": " + std::to_string(gaps - kMaxGapWarnings) +
                        " more gaps not listed (" + std::to_string(gaps) + " in all)");
  }
}

std::vector<ImuSample> Read(const std::string& path, std::vector<std::string>* warnings) {
  CsvReader csv(path, internal::FieldSeparator::kComma, Columns());
  internal::CheckHeaderVariant(&csv, HeaderVariants(),
                               "the columns are the timestamp, the angular rate x y z, the specific force x y z",
                               warnings);
  std::vector<ImuSample> samples;
  std::vector<std::int64_t> lines;
  const std::size_t rows = csv.RowsToReserve();
  samples.reserve(rows);
  lines.reserve(rows);
  while (csv.NextRow()) {
    ImuSample s;
    s.t_ns = csv.Timestamp(kTime);
    if (!samples.empty() && s.t_ns <= samples.back().t_ns) {
      csv.FailColumn(kTime, std::string(s.t_ns == samples.back().t_ns ? "repeats" : "is before") +
                                " the timestamp on line " + std::to_string(lines.back()) +
                                "; timestamps must be strictly increasing");
    }
    for (int i = 0; i < 3; ++i) {
      s.omega_b[i] = csv.DoubleIn(kOmegaX + i, plausible::kAngularRate);
      s.f_b[i] = csv.DoubleIn(kForceX + i, plausible::kSpecificForce);
    }
    samples.push_back(s);
    lines.push_back(csv.line());
  }
  if (samples.size() < kMinSamples) {
    csv.FailFile("needs at least 2 samples, got " + std::to_string(samples.size()));
  }
  if (warnings != nullptr) ReportGaps(path, samples, lines, warnings);
  return samples;
}

}  // namespace

TimeNs MedianInterval(const std::vector<ImuSample>& samples) {
  // Timestamps are non-negative and increasing, so differences fit.
  std::vector<TimeNs> intervals(samples.size() - 1);
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) intervals[k] = samples[k + 1].t_ns - samples[k].t_ns;
  const auto middle = intervals.begin() + static_cast<std::ptrdiff_t>(intervals.size() / 2);
  std::nth_element(intervals.begin(), middle, intervals.end());
  return *middle;
}

StatusOr<std::vector<ImuSample>> ReadImuCsv(const std::string& path,
                                            std::vector<std::string>* warnings) {
  try {
    return Read(path, warnings);
  } catch (const internal::CsvError& e) {
    return Status::Error(e.what());
  }
}

Status WriteImuCsv(const std::string& path, const std::vector<ImuSample>& samples) {
  std::string text;
  text.reserve((samples.size() + 1) * kBytesPerLine);
  internal::AppendHeader(Columns(), ",", &text);
  for (const ImuSample& s : samples) {
    internal::AppendInteger(s.t_ns, &text);
    for (int i = 0; i < 3; ++i) {
      text.push_back(',');
      internal::AppendNumber(s.omega_b[i], &text);
    }
    for (int i = 0; i < 3; ++i) {
      text.push_back(',');
      internal::AppendNumber(s.f_b[i], &text);
    }
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
