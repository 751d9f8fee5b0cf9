#ifndef OBSLAM_CORE_SRC_CSV_READER_H_
#define OBSLAM_CORE_SRC_CSV_READER_H_

// Line-oriented numeric text files (the CSV files of a dataset, EuRoC files,
// TUM trajectories): reading them fast and rejecting every malformed line with
// a message that names the file, the line and the column, and writing numbers
// so that they read back exactly.
//
// Reading: the file (a regular file; a FIFO, a device or a directory is
// refused, regular_file.h) is streamed in chunks of kCsvChunkBytes and walked
// line by line (1-based line numbers, "\n" or "\r\n" endings, an optional
// UTF-8 byte-order mark), so memory holds one chunk and one line, not the
// file. A line longer than kMaxCsvLineBytes, or one holding a NUL byte, is
// an error (a binary file, not text). Fields are split on ',' (kComma) or on runs of spaces and tabs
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

#include "obslam/core/plausible_ranges.h"
#include "regular_file.h"

namespace obslam::internal {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class FieldSeparator { kComma, kWhitespace };

// Files larger than this are refused before they are read: 2 GiB of IMU rows
// are 25 million samples, 1.4 GB in memory.
inline constexpr std::uint64_t kMaxCsvBytes = std::uint64_t{1} << 31;
inline constexpr std::size_t kMaxReservedRows = std::size_t{1} << 22;
inline constexpr std::size_t kCsvChunkBytes = std::size_t{1} << 20;
inline constexpr std::size_t kMaxCsvLineBytes = std::size_t{1} << 16;

class CsvReader {
 public:
  // Opens the file `path`. `columns` are the names of the columns, in order,
  // without the header's leading '#'; they appear in messages and, for
  // kComma files, must be the header. Throws CsvError if the file cannot be
  // read, is not a regular file or is larger than kMaxCsvBytes.
  CsvReader(std::string path, FieldSeparator separator, std::vector<std::string> columns);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }

  // Whether line 1 is the header of `columns` (tells formats apart).
  bool FirstLineIsHeader(const std::vector<std::string>& columns) const;
  // Checks that line 1 is the header of columns(); throws on an empty file, a
  // first line that is not a header, or a header naming other columns.
  void ReadHeader();
  // Reads the header line — '#' then the names, or the names alone when the
  // first of them is not a number — and returns its names; throws on an empty
  // file, a first line of data, or a header with another number of columns.
  std::vector<std::string> ReadHeaderNames();

  // Moves to the next data line and splits it into fields; returns false at
  // the end of the file. Throws if the line has the wrong number of fields.
  bool NextRow();
  // 1-based number of the current line.
  std::int64_t line() const { return line_; }
  // How many rows to reserve room for: an estimate from the file's size, at
  // most kMaxReservedRows (vectors grow beyond).
  std::size_t RowsToReserve() const;

  // The fields of the current row, by 0-based column index (messages count
  // columns from 1).
  std::string_view Field(std::size_t column) const { return fields_[column]; }
  std::int64_t Int64(std::size_t column) const;
  int Int(std::size_t column) const;
  double Double(std::size_t column) const;  // finite
  // A number within `range` (plausible_ranges.h).
  double DoubleIn(std::size_t column, const PlausibleRange& range) const;
  // A timestamp [ns] in [0, plausible::kMaxTimestampNs].
  std::int64_t Timestamp(std::size_t column) const;

  [[noreturn]] void FailColumn(std::size_t column, const std::string& message) const;
  [[noreturn]] void FailLine(const std::string& message) const;
  [[noreturn]] void FailFile(const std::string& message) const;

  // "'text'", escaped and cut after a few dozen characters, for messages
  // (message_text.h).
  static std::string Quote(std::string_view text);

 private:
  // The next line of the file (without its ending), or false at the end; the
  // view is valid until the next call.
  bool NextLine(std::string_view* text);
  // Reads the next line from the file into `text`.
  bool ReadLine(std::string_view* text);
  bool FillChunk();
  void Split(std::string_view text, FieldSeparator separator,
             std::vector<std::string_view>* fields) const;
  std::string HeaderText() const;

  std::string path_;
  FieldSeparator separator_;
  std::vector<std::string> columns_;
  InputFile file_;
  std::unique_ptr<char[]> chunk_;  // not zero-filled first
  std::size_t chunk_capacity_ = 0; // kCsvChunkBytes, or less for a small file
  std::size_t chunk_size_ = 0;     // bytes of chunk_ holding data
  std::size_t pos_ = 0;            // next unread byte of chunk_
  bool at_end_ = false;            // the file is read to its end
  std::string long_line_;          // a line that spans chunks
  std::string first_line_;         // line 1, read ahead (FirstLineIsHeader)
  bool first_line_pending_ = false;
  bool first_line_read_ = false;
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
