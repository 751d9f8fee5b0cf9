#ifndef OBSLAM_CORE_IMU_CSV_H_
#define OBSLAM_CORE_IMU_CSV_H_

// IMU logs in EuRoC's ASL format (mav0/imu0/data.csv; a dataset's imu.csv).
//
// The first line is the header, these 7 columns (spaces after the commas are
// accepted; so are other tools' names for the same columns in the same order,
// such as Kalibr's "timestamp,omega_x,omega_y,omega_z,alpha_x,alpha_y,alpha_z"
// or "#time(ns),wx,wy,wz,ax,ay,az", with stated units checked: csv_header.h):
//   #timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],
//    a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]
// then one sample per line:
//   timestamp   int64 nanoseconds
//   w_RS_S_*    angular rate of the IMU, its own (body) axes   [rad/s]  -> omega_b
//   a_RS_S_*    specific force, body axes                      [m/s^2]  -> f_b
// Sample k holds over [t_k, t_k+1) (imu_sample.h). Example line:
//   1403715523912140000,-0.0006981317,0.0195476876,0.0767944871,9.218251,0.3023717083,-3.1544724167
//
// Rules: at least 2 samples; timestamps strictly increasing (a repeated or
// decreasing timestamp is an error naming both lines); numbers finite; blank
// lines are ignored. A gap — an interval longer than 1.5 times the median
// interval — is not an error but a warning naming the two lines. Errors read
// "imu.csv:12: column 3 (w_RS_S_y [rad s^-1]): expected a number, got 'x'".

#include <string>
#include <vector>

#include "obslam/core/imu_sample.h"
#include "obslam/core/status.h"

namespace obslam {

// Intervals longer than this multiple of the median interval are gaps.
inline constexpr double kImuGapFactor = 1.5;

// Reads an IMU log. Gap warnings (at most 10, then one line counting the
// rest), each starting with the path, are appended to `warnings` if given.
StatusOr<std::vector<ImuSample>> ReadImuCsv(const std::string& path,
                                            std::vector<std::string>* warnings = nullptr);

// The median interval between consecutive samples [ns] (at least 2 samples).
TimeNs MedianInterval(const std::vector<ImuSample>& samples);

// Writes samples in the format above, every number in the shortest text that
// reads back exactly. The file is replaced atomically.
Status WriteImuCsv(const std::string& path, const std::vector<ImuSample>& samples);

}  // namespace obslam

#endif  // OBSLAM_CORE_IMU_CSV_H_
