#ifndef OBSLAM_CORE_SRC_CSV_READER_H_
#define OBSLAM_CORE_SRC_CSV_READER_H_

// Line-oriented numeric text files (the CSV files of a dataset, EuRoC files,
// TUM trajectories): reading them fast and rejecting every malformed line with
// a message that names the file, the line and the column, and writing numbers
// so that they read back exactly.
//
// Reading: the whole file is read in one call, then walked line by line
// (1-based line numbers, "\n" or "\r\n" endings, an optional UTF-8 byte-order
// mark). Fields are split on ',' (kComma) or on runs of spaces and tabs
// (kWhitespace, TUM), and trimmed of spaces and tabs. Numbers are parsed with
// std::from_chars: the whole field must be the number (no trailing text),
// doubles must be finite. Blank lines are skipped; with kWhitespace, lines
// whose first non-blank character is '#' are comments and are skipped too.
//
// A kComma file starts with a header line: '#' then the column names
// separated by ',' (spaces after the commas, as in EuRoC's files, are
// accepted). Errors are thrown as CsvError, caught by each reader at its
// boundary and returned as a Status:
//   "PATH:LINE: column N (COLUMN NAME): what is wrong"
//   "PATH:LINE: what is wrong"         (the line as a whole)
//   "PATH: what is wrong"              (the file as a whole)
//
// Writing: AppendNumber writes a double in the shortest text that parses back
// to the identical double (std::to_chars), so every writer's output reads
// back bit for bit.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace obslam::internal {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FieldSeparator { kComma, kWhitespace };

// Files larger than this are refused before they are read.
inline constexpr std::size_t kMaxCsvBytes = std::size_t{1} << 31;
inline constexpr std::size_t kMaxReservedRows = std::size_t{1} << 22;

class CsvReader {
 public:
  // Reads the file `path`. `columns` are the names of the columns, in order,
  // without the header's leading '#'; they appear in messages and, for
  // kComma files, must be the header. Throws CsvError if the file cannot be
  // read or is larger than kMaxCsvBytes.
  CsvReader(std::string path, FieldSeparator separator, std::vector<std::string> columns);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }

  // Whether line 1 is the header of `columns` (tells formats apart).
  bool FirstLineIsHeader(const std::vector<std::string>& columns) const;
  // Checks that line 1 is the header of columns(); throws on an empty file, a
  // first line that is not a header, or a header naming other columns.
  void ReadHeader();

  // Moves to the next data line and splits it into fields; returns false at
  // the end of the file. Throws if the line has the wrong number of fields.
  bool NextRow();
  // 1-based number of the current line.
  std::int64_t line() const { return line_; }
  // How many rows to reserve room for: the lines not yet read that are long
  // enough to be a row, at most kMaxReservedRows (vectors grow beyond).
  std::size_t RowsToReserve() const;

  // The fields of the current row, by 0-based column index (messages count
  // columns from 1).
  std::string_view Field(std::size_t column) const { return fields_[column]; }
  std::int64_t Int64(std::size_t column) const;
  int Int(std::size_t column) const;
  double Double(std::size_t column) const;  // finite

  [[noreturn]] void FailColumn(std::size_t column, const std::string& message) const;
  [[noreturn]] void FailLine(const std::string& message) const;
  [[noreturn]] void FailFile(const std::string& message) const;

  // "'text'", cut after a few dozen characters, for messages.
  static std::string Quote(std::string_view text);

 private:
  // The next line of the file (without its ending), or false at the end.
  bool NextLine(std::string_view* text);
  void Split(std::string_view text, FieldSeparator separator,
             std::vector<std::string_view>* fields) const;
  std::string HeaderText() const;

  std::string path_;
  FieldSeparator separator_;
  std::vector<std::string> columns_;
  std::unique_ptr<char[]> buffer_;  // the file, not zero-filled first
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t line_ = 0;
  std::vector<std::string_view> fields_;
};

// Quaternion columns: the 4 numbers q[0..3], read from the columns starting at
// first_column, must have a norm within kQuaternionNormTolerance of 1 (else
// throws, naming the columns). They are then divided by their norm, unless it
// is already 1 to within kUnitNormRounding, so that unit quaternions written
// by obslam read back unchanged.
inline constexpr double kQuaternionNormTolerance = 1e-3;
inline constexpr double kUnitNormRounding = 4.0 * 2.220446049250313e-16;
void NormalizeQuaternion(const CsvReader& csv, std::size_t first_column, double q[4]);

// Appends the shortest decimal text that parses back to exactly `value`
// ("0.1", "1e+09", "-2.5e-07"); `value` is finite.
void AppendNumber(double value, std::string* out);
void AppendInteger(std::int64_t value, std::string* out);
std::string NumberText(double value);

// Appends '#' then the column names joined by `separator`, then '\n'.
void AppendHeader(const std::vector<std::string>& columns, std::string_view separator,
                  std::string* out);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_CSV_READER_H_
