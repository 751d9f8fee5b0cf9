#ifndef OBSLAM_CORE_SRC_CSV_HEADER_H_
#define OBSLAM_CORE_SRC_CSV_HEADER_H_

// Header lines that other tools write for the same columns (EuRoC, TUM-VI,
// OpenVINS, Kalibr, ROS exports), for the readers of imu.csv and EuRoC ground
// truth. Like evo, the columns are read by position; unlike evo, the header is
// checked so that a file in another order or unit is refused rather than
// misread:
//   - the number of columns must be the format's;
//   - each name is placed by recognisable words: lower-cased, without
//     '#', spaces, '_', '-' and '.', and without a unit in [] or (), it must be
//     one of the column's spellings (a prefix such as "p", "pos", "p_RS_R" and
//     the axis), e.g. "#time(ns)", "px", "q_RS_w []", "omega_x", "bax";
//   - a name recognised as another column is an error naming both ("column 5
//     names 'qx', the quaternion's x; column 5 is the quaternion's w");
//   - a unit stated in [] or () must be one of the column's (ns; m; m/s;
//     rad/s; m/s^2 in either spelling); another unit is an error;
//   - a name that cannot be placed is read by its position, with a warning.
// A header line without the leading '#' (Kalibr's imu.csv) is accepted when
// its first field is not a number.

#include <string>
#include <vector>

#include "csv_reader.h"

namespace obslam::internal {

struct ColumnNames {
  const char* quantity;               // for messages: "the quaternion's w"
  std::vector<std::string> spellings;  // normalised names
  // Normalised units accepted (without spaces), the readable one first;
  // empty: unitless ("[]").
  std::vector<std::string> units;
};

// Spellings: every prefix followed by `axis` ("x", "w", ...).
std::vector<std::string> Spellings(const std::vector<std::string>& prefixes, const std::string& axis);

// Checks the header of `csv` (CsvReader::ReadHeaderNames) against `columns`,
// one per column of csv.columns(); throws CsvError as above, appends a
// warning "PATH:LINE: column N (NAME): ..." per name it cannot place.
// `order` describes the format's column order for messages.
void CheckHeaderVariant(CsvReader* csv, const std::vector<ColumnNames>& columns, const std::string& order,
                        std::vector<std::string>* warnings);

}  // namespace obslam::internal

#endif  // OBSLAM_CORE_SRC_CSV_HEADER_H_
