#include "csv_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <system_error>

#include "obslam/core/message_text.h"

namespace obslam::internal {

namespace {

constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
constexpr std::size_t kMaxQuotedChars = 40;
// Longest shortest-form double ("-2.2250738585072014e-308") plus slack.
constexpr std::size_t kNumberBufferSize = 32;

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view s) {
  std::size_t begin = 0;
  std::size_t end = s.size();
  while (begin < end && IsBlank(s[begin])) ++begin;
  while (end > begin && IsBlank(s[end - 1])) --end;
  return s.substr(begin, end - begin);
}

}  // namespace

CsvReader::CsvReader(std::string path, FieldSeparator separator, std::vector<std::string> columns)
    : path_(std::move(path)), separator_(separator), columns_(std::move(columns)) {
  StatusOr<InputFile> file = InputFile::Open(path_);
  if (!file.ok()) throw CsvError(file.status().message());
  file_ = std::move(file).value();
  if (file_.size() > kMaxCsvBytes) {
    FailFile(ByteSizeText(file_.size()) + ", larger than the " + ByteSizeText(kMaxCsvBytes) +
             " obslam reads in one file");
  }
  chunk_capacity_ = static_cast<std::size_t>(std::min<std::uint64_t>(file_.size() + 1, kCsvChunkBytes));
  chunk_.reset(new char[chunk_capacity_]);
  fields_.reserve(columns_.size() + 1);
  if (FillChunk() && std::string_view(chunk_.get(), chunk_size_).substr(0, kByteOrderMark.size()) == kByteOrderMark) {
    pos_ = kByteOrderMark.size();
  }
  std::string_view first;
  if (ReadLine(&first)) {
    first_line_ = std::string(first);
    first_line_pending_ = true;
  }
}

bool CsvReader::FillChunk() {
  if (at_end_) return false;
  StatusOr<std::size_t> got = file_.Read(chunk_.get(), chunk_capacity_);
  if (!got.ok()) throw CsvError(got.status().message());
  chunk_size_ = got.value();
  pos_ = 0;
  at_end_ = chunk_size_ == 0;
  return !at_end_;
}

bool CsvReader::ReadLine(std::string_view* text) {
  long_line_.clear();
  bool spanning = false;   // the line is being gathered in long_line_
  bool too_long = false;
  while (true) {
    if (pos_ >= chunk_size_ && !FillChunk()) {
      if (!spanning) return false;
      *text = long_line_;  // the last line, without a line ending
      break;
    }
    const char* begin = chunk_.get() + pos_;
    const std::size_t remaining = chunk_size_ - pos_;
    const char* newline = static_cast<const char*>(std::memchr(begin, '\n', remaining));
    const std::size_t length = newline != nullptr ? static_cast<std::size_t>(newline - begin) : remaining;
    pos_ += newline != nullptr ? length + 1 : length;
    if (newline != nullptr && !spanning) {
      *text = std::string_view(begin, length);
      break;
    }
    if (long_line_.size() + length > kMaxCsvLineBytes) too_long = true;
    if (too_long || std::memchr(begin, '\0', length) != nullptr) {
      *text = std::string_view(begin, length);  // rejected below
      break;
    }
    long_line_.append(begin, length);
    spanning = true;
    if (newline != nullptr) {
      *text = long_line_;
      break;
    }
  }
  ++line_;
  if (std::memchr(text->data(), '\0', text->size()) != nullptr) {
    FailLine("holds a NUL byte: a binary file, not text");
  }
  if (too_long || text->size() > kMaxCsvLineBytes) {
    FailLine("longer than " + ByteSizeText(kMaxCsvLineBytes) + ": not a line of a text file");
  }
  if (!text->empty() && text->back() == '\r') text->remove_suffix(1);
  return true;
}

bool CsvReader::NextLine(std::string_view* text) {
  if (first_line_pending_) {
    first_line_pending_ = false;
    *text = first_line_;
    return true;
  }
  return ReadLine(text);
}

void CsvReader::Split(std::string_view text, FieldSeparator separator,
                      std::vector<std::string_view>* fields) const {
  fields->clear();
  if (separator == FieldSeparator::kComma) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      fields->push_back(Trim(text.substr(start, comma - start)));
      if (comma == std::string_view::npos) return;
      start = comma + 1;
    }
  }
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && IsBlank(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !IsBlank(text[i])) ++i;
    if (i > start) fields->push_back(text.substr(start, i - start));
  }
}

std::string CsvReader::HeaderText() const {
  std::string header;
  AppendHeader(columns_, ",", &header);
  header.pop_back();  // the '\n'
  return header;
}

bool CsvReader::FirstLineIsHeader(const std::vector<std::string>& columns) const {
  const std::string_view first = Trim(first_line_);
  if (first.empty() || first.front() != '#') return false;
  std::vector<std::string_view> names;
  Split(first.substr(1), FieldSeparator::kComma, &names);
  if (names.size() != columns.size()) return false;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != columns[i]) return false;
  }
  return true;
}

std::vector<std::string> CsvReader::ReadHeaderNames() {
  std::string_view first;
  do {  // blank lines before the header are skipped
    if (!NextLine(&first)) FailFile("empty file; expected the header line '" + HeaderText() + "'");
    first = Trim(first);
  } while (first.empty());
  std::vector<std::string_view> names;
  const bool hash = first.front() == '#';
  Split(hash ? first.substr(1) : first, FieldSeparator::kComma, &names);
  std::int64_t number = 0;
  const std::string_view lead = names.front();
  const bool numeric = !lead.empty() && (std::from_chars(lead.data(), lead.data() + lead.size(), number).ec ==
                                             std::errc() || lead.front() == '-' || lead.front() == '.');
  if (!hash && numeric) {
    FailLine("missing header line; expected '" + HeaderText() + "', got " + Quote(first));
  }
  if (names.size() != columns_.size()) {
    FailLine("header has " + std::to_string(names.size()) + " columns, expected " +
             std::to_string(columns_.size()) + " ('" + HeaderText() + "')");
  }
  return std::vector<std::string>(names.begin(), names.end());
}

void CsvReader::ReadHeader() {
  std::string_view first;
  do {  // blank lines before the header are skipped
    if (!NextLine(&first)) FailFile("empty file; expected the header line '" + HeaderText() + "'");
    first = Trim(first);
  } while (first.empty());
  if (first.front() != '#') {
    FailLine("missing header line; expected '" + HeaderText() + "', got " + Quote(first));
  }
  std::vector<std::string_view> names;
  Split(first.substr(1), FieldSeparator::kComma, &names);
  if (names.size() != columns_.size()) {
    FailLine("header has " + std::to_string(names.size()) + " columns, expected " +
             std::to_string(columns_.size()) + " ('" + HeaderText() + "')");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != columns_[i]) {
      FailColumn(i, "header names " + Quote(names[i]) + ", expected '" + columns_[i] + "'");
    }
  }
}

std::size_t CsvReader::RowsToReserve() const {
  // A row of ours holds about 8 characters or more per column.
  const std::uint64_t estimate = file_.size() / (8 * columns_.size()) + 1;
  return static_cast<std::size_t>(std::min<std::uint64_t>(estimate, kMaxReservedRows));
}

bool CsvReader::NextRow() {
  std::string_view text;
  while (NextLine(&text)) {
    const std::string_view trimmed = Trim(text);
    if (trimmed.empty()) continue;
    if (separator_ == FieldSeparator::kWhitespace && trimmed.front() == '#') continue;
    Split(trimmed, separator_, &fields_);
    if (fields_.size() != columns_.size()) {
      FailLine("expected " + std::to_string(columns_.size()) + " columns, got " +
               std::to_string(fields_.size()));
    }
    return true;
  }
  return false;
}

std::int64_t CsvReader::Int64(std::size_t column) const {
  const std::string_view s = fields_[column];
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range) {
    FailColumn(column, "integer out of range, got " + Quote(s));
  }
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) {
    FailColumn(column, "expected an integer, got " + Quote(s));
  }
  return value;
}

int CsvReader::Int(std::size_t column) const {
  const std::int64_t value = Int64(column);
  if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
    FailColumn(column, "integer out of range, got " + Quote(fields_[column]));
  }
  return static_cast<int>(value);
}

double CsvReader::Double(std::size_t column) const {
  const std::string_view s = fields_[column];
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range) {
    FailColumn(column, "number out of range, got " + Quote(s));
  }
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) {
    FailColumn(column, "expected a number, got " + Quote(s));
  }
  if (!std::isfinite(value)) FailColumn(column, "must be finite, got " + Quote(s));
  return value;
}

double CsvReader::DoubleIn(std::size_t column, const PlausibleRange& range) const {
  const double v = Double(column);
  if (!range.Contains(v)) FailColumn(column, range.Outside(v));
  return v;
}

std::int64_t CsvReader::Timestamp(std::size_t column) const {
  const std::int64_t t = Int64(column);
  if (t < 0) FailColumn(column, "timestamps must not be negative");
  if (t > plausible::kMaxTimestampNs) {
    FailColumn(column, "timestamp " + Quote(fields_[column]) + " after 2^62 ns (the year 2116)");
  }
  return t;
}

void CsvReader::FailColumn(std::size_t column, const std::string& message) const {
  FailLine("column " + std::to_string(column + 1) + " (" + columns_[column] + "): " + message);
}

void CsvReader::FailLine(const std::string& message) const {
  throw CsvError(path_ + ":" + std::to_string(line_) + ": " + message);
}

void CsvReader::FailFile(const std::string& message) const {
  throw CsvError(path_ + ": " + message);
}

std::string CsvReader::Quote(std::string_view text) { return QuoteForMessage(text, kMaxQuotedChars); }

void NormalizeQuaternion(const CsvReader& csv, std::size_t first_column, double q[4]) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
    csv.FailColumn(first_column, "the quaternion in columns " + std::to_string(first_column + 1) +
                                     "-" + std::to_string(first_column + 4) + " has norm " +
                                     NumberText(norm) + "; expected 1 (within 1e-3)");
  }
  if (std::abs(norm - 1.0) <= kUnitNormRounding) return;
  for (int i = 0; i < 4; ++i) q[i] /= norm;
}

void AppendNumber(double value, std::string* out) {
  char buffer[kNumberBufferSize];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

void AppendInteger(std::int64_t value, std::string* out) {
  char buffer[kNumberBufferSize];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, result.ptr);
}

std::string NumberText(double value) {
  std::string text;
  AppendNumber(value, &text);
  return text;
}

void AppendHeader(const std::vector<std::string>& columns, std::string_view separator,
                  std::string* out) {
  out->push_back('#');
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) out->append(separator);
    out->append(columns[i]);
  }
  out->push_back('\n');
}

}  // namespace obslam::internal
