#include "csv_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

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
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) FailFile("is a directory, not a file");
  std::ifstream in(path_, std::ios::binary);
  if (!in) FailFile("cannot open file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) FailFile("cannot read file");
  if (static_cast<std::size_t>(size) > kMaxCsvBytes) FailFile("file larger than 2 GiB");
  in.seekg(0, std::ios::beg);
  buffer_.reset(new char[static_cast<std::size_t>(size)]);
  in.read(buffer_.get(), size);
  if (!in) FailFile("cannot read file");
  text_ = std::string_view(buffer_.get(), static_cast<std::size_t>(size));
  if (text_.substr(0, kByteOrderMark.size()) == kByteOrderMark) {
    pos_ = kByteOrderMark.size();
  }
  fields_.reserve(columns_.size() + 1);
}

bool CsvReader::NextLine(std::string_view* text) {
  if (pos_ >= text_.size()) return false;
  const char* begin = text_.data() + pos_;
  const std::size_t remaining = text_.size() - pos_;
  const void* newline = std::memchr(begin, '\n', remaining);
  const std::size_t length =
      newline != nullptr ? static_cast<std::size_t>(static_cast<const char*>(newline) - begin)
                         : remaining;
  pos_ += newline != nullptr ? length + 1 : length;
  ++line_;
  *text = std::string_view(begin, length);
  if (!text->empty() && text->back() == '\r') text->remove_suffix(1);
  return true;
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
  std::string_view first = text_.substr(pos_, text_.find('\n', pos_) - pos_);
  if (!first.empty() && first.back() == '\r') first.remove_suffix(1);
  first = Trim(first);
  if (first.empty() || first.front() != '#') return false;
  std::vector<std::string_view> names;
  Split(first.substr(1), FieldSeparator::kComma, &names);
  if (names.size() != columns.size()) return false;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != columns[i]) return false;
  }
  return true;
}

void CsvReader::ReadHeader() {
  if (text_.find_first_not_of(" \t\r\n", pos_) == std::string_view::npos) {
    FailFile("empty file; expected the header line '" + HeaderText() + "'");
  }
  std::string_view first;
  NextLine(&first);
  first = Trim(first);
  if (first.empty() || first.front() != '#') {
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
  const std::string_view rest = text_.substr(pos_);
  const auto lines = static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n')) + 1;
  // A row holds at least one character per column and a separator between.
  const std::size_t min_row_bytes = 2 * columns_.size();
  return std::min({lines, rest.size() / min_row_bytes + 1, kMaxReservedRows});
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

void CsvReader::FailColumn(std::size_t column, const std::string& message) const {
  FailLine("column " + std::to_string(column + 1) + " (" + columns_[column] + "): " + message);
}

void CsvReader::FailLine(const std::string& message) const {
  throw CsvError(path_ + ":" + std::to_string(line_) + ": " + message);
}

void CsvReader::FailFile(const std::string& message) const {
  throw CsvError(path_ + ": " + message);
}

std::string CsvReader::Quote(std::string_view text) {
  if (text.size() <= kMaxQuotedChars) return "'" + std::string(text) + "'";
  return "'" + std::string(text.substr(0, kMaxQuotedChars)) + "...'";
}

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
