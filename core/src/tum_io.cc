#include "obslam/core/tum_io.h"

#include <charconv>
#include <cstdint>

#include "csv_reader.h"
#include "obslam/core/file_io.h"

namespace obslam {

namespace {

using internal::CsvReader;

constexpr std::size_t kNanosecondDigits = 9;
// Largest whole number of seconds whose nanoseconds (plus a rounding carry)
// stay within plausible::kMaxTimestampNs (2^62 ns).
constexpr std::int64_t kMaxSeconds = 4'611'686'017;
constexpr std::size_t kBytesPerLine = 160;
constexpr char kHeaderComment[] = "# timestamp tx ty tz qx qy qz qw\n";

enum Column : std::size_t { kTime, kX, kY, kZ, kQx, kQy, kQz, kQw };

const std::vector<std::string>& Columns() {
  static const std::vector<std::string> kColumns = {
      "timestamp [s]", "tx [m]", "ty [m]", "tz [m]", "qx", "qy", "qz", "qw"};
  return kColumns;
}

bool AllDigits(std::string_view s) {
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// Seconds as text to nanoseconds: exact for plain decimals.
TimeNs ParseTime(const CsvReader& csv) {
  const std::string_view s = csv.Field(kTime);
  const auto fail_range = [&csv, s]() {
    csv.FailColumn(kTime, "time out of range (at most 4611686017 s, 2^62 ns), got " + CsvReader::Quote(s));
  };
  if (s.find_first_of("eE") != std::string_view::npos) {
    const double seconds = csv.Double(kTime);
    if (seconds < 0.0) csv.FailColumn(kTime, "timestamps must not be negative");
    if (!(seconds <= static_cast<double>(kMaxSeconds))) fail_range();
    return FromSeconds(seconds);
  }
  const std::size_t dot = s.find('.');
  const std::string_view whole = s.substr(0, dot);
  const std::string_view fraction = dot == std::string_view::npos ? "" : s.substr(dot + 1);
  if (whole.empty() || !AllDigits(whole) ||
      (dot != std::string_view::npos && (fraction.empty() || !AllDigits(fraction)))) {
    if (s.front() == '-') csv.FailColumn(kTime, "timestamps must not be negative");
    csv.FailColumn(kTime, "expected a time in seconds, got " + CsvReader::Quote(s));
  }
  std::int64_t seconds = 0;
  const auto result = std::from_chars(whole.data(), whole.data() + whole.size(), seconds);
  if (result.ec != std::errc() || seconds > kMaxSeconds) fail_range();
  std::int64_t ns = 0;
  for (std::size_t i = 0; i < kNanosecondDigits; ++i) {
    ns = 10 * ns + (i < fraction.size() ? fraction[i] - '0' : 0);
  }
  if (fraction.size() > kNanosecondDigits && fraction[kNanosecondDigits] >= '5') ++ns;
  return seconds * kNanosecondsPerSecond + ns;
}

std::vector<StampedPose> Read(const std::string& path) {
  CsvReader csv(path, internal::FieldSeparator::kWhitespace, Columns());
  std::vector<StampedPose> poses;
  poses.reserve(csv.RowsToReserve());
  std::int64_t previous_line = 0;
  while (csv.NextRow()) {
    StampedPose pose;
    pose.t_ns = ParseTime(csv);
    if (!poses.empty() && pose.t_ns <= poses.back().t_ns) {
      csv.FailColumn(kTime, std::string(pose.t_ns == poses.back().t_ns ? "repeats" : "is before") +
                                " the timestamp on line " + std::to_string(previous_line) +
                                "; timestamps must be strictly increasing");
    }
    for (int i = 0; i < 3; ++i) pose.p_n[i] = csv.DoubleIn(kX + i, plausible::kPosition);
    double q[4] = {csv.Double(kQx), csv.Double(kQy), csv.Double(kQz), csv.Double(kQw)};
    internal::NormalizeQuaternion(csv, kQx, q);
    pose.q_nb = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
    poses.push_back(pose);
    previous_line = csv.line();
  }
  if (poses.empty()) csv.FailFile("no poses (expected lines 't x y z qx qy qz qw')");
  return poses;
}

void AppendTime(TimeNs t, std::string* out) {
  if (t < 0) out->push_back('-');
  const std::uint64_t magnitude =
      t < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(t) : static_cast<std::uint64_t>(t);
  const auto per_second = static_cast<std::uint64_t>(kNanosecondsPerSecond);
  internal::AppendInteger(static_cast<std::int64_t>(magnitude / per_second), out);
  out->push_back('.');
  char digits[kNanosecondDigits];
  std::uint64_t ns = magnitude % per_second;
  for (std::size_t i = kNanosecondDigits; i-- > 0;) {
    digits[i] = static_cast<char>('0' + ns % 10);
    ns /= 10;
  }
  out->append(digits, kNanosecondDigits);
}

}  // namespace

StatusOr<std::vector<StampedPose>> ReadTum(const std::string& path) {
  try {
    return Read(path);
  } catch (const internal::CsvError& e) {
    return Status::Error(e.what());
  }
}

Status WriteTum(const std::string& path, const std::vector<StampedPose>& poses) {
  std::string text = kHeaderComment;
  text.reserve((poses.size() + 1) * kBytesPerLine);
  for (const StampedPose& pose : poses) {
    AppendTime(pose.t_ns, &text);
    for (int i = 0; i < 3; ++i) {
      text.push_back(' ');
      internal::AppendNumber(pose.p_n[i], &text);
    }
    for (double c : {pose.q_nb.x(), pose.q_nb.y(), pose.q_nb.z(), pose.q_nb.w()}) {
      text.push_back(' ');
      internal::AppendNumber(c, &text);
    }
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
