// Header lines other tools write for the columns of imu.csv and of EuRoC
// ground truth (csv_header.h): the same columns in the same order are read,
// whatever their spelling; another order or a stated unit that differs is
// refused naming the column; a name that cannot be placed is read by position
// with a warning.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"

namespace obslam {
namespace {

using testing::BadInput;
using testing::ExpectRejected;
using testing::ScratchDir;
using testing::WriteText;

constexpr char kGroundTruthRow[] =
    "1403715524922140000,0.515292,1.996597,0.971028,0.161869,0.790012,-0.205215,0.554587,"
    "-0.006748,-0.01478,-0.00455,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086\n";

TEST(HeaderVariants, GroundTruthOfOtherToolsIsRead) {
  ScratchDir dir;
  const std::vector<std::string> headers = {
      // EuRoC's own, with and without spaces.
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], "
      "v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], "
      "b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]",
      // OpenVINS (issue 11: "header names 'time(ns)', expected 'timestamp'").
      "#time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz",
      // Other spellings and units, no '#'.
      "timestamp_ns, x, y, z, w, qx, qy, qz, vel_x [m/s], vel_y [m/s], vel_z [m/s], bg_x [rad/s], bg_y (rad/s), "
      "bg_z, ba_x [m/s^2], ba_y [m/s^2], ba_z [m/s^2]"};
  for (const std::string& header : headers) {
    WriteText(dir.File("gt.csv"), header + "\n" + kGroundTruthRow);
    std::vector<std::string> warnings;
    const StatusOr<std::vector<GroundTruthState>> gt = ReadEurocGroundTruth(dir.File("gt.csv"), &warnings);
    ASSERT_TRUE(gt.ok()) << header << "\n" << gt.status().message();
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_EQ(gt.value().size(), 1u);
    EXPECT_EQ(gt.value()[0].t_ns, 1403715524922140000);
    EXPECT_EQ(gt.value()[0].p_n.x(), 0.515292);
    EXPECT_NEAR(gt.value()[0].q_nb.w(), 0.161869, 1e-3);
    EXPECT_EQ(gt.value()[0].biases.accel.z(), 0.093086);
  }
}

TEST(HeaderVariants, GroundTruthInAnotherOrderOrUnitIsRefused) {
  ScratchDir dir;
  const std::string tail = ",vx,vy,vz,bwx,bwy,bwz,bax,bay,baz\n";
  ExpectRejected(
      {// TUM's quaternion order in EuRoC's columns would be misread as w = qx.
       {"#time(ns),px,py,pz,qx,qy,qz,qw" + tail + kGroundTruthRow, ":1: ",
        "column 5 (q_RS_w []): header names 'qx', the quaternion's x; column 5 is the quaternion's w (EuRoC's "
        "order: timestamp, position x y z, quaternion w x y z, velocity x y z, gyro bias x y z, accelerometer bias "
        "x y z)"},
       {"#time(s),px,py,pz,qw,qx,qy,qz" + tail + kGroundTruthRow, ":1: ",
        "column 1 (timestamp): header 'time(s)' states the unit 's'; the timestamp is in ns"},
       {"#time(ns),px [mm],py,pz,qw,qx,qy,qz" + tail + kGroundTruthRow, ":1: ",
        "column 2 (p_RS_R_x [m]): header 'px [mm]' states the unit 'mm'; the position x is in m"},
       {"#time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx [deg/s],bwy,bwz,bax,bay,baz\n" + std::string(kGroundTruthRow),
        ":1: ", "column 12 (b_w_RS_S_x [rad s^-1]): header 'bwx [deg/s]' states the unit 'deg/s'; the gyro bias x "
                "is in rad/s"},
       {"#time(ns),px,py,pz,qw,qx,qy,qz\n" + std::string(kGroundTruthRow), ":1: ", "header has 8 columns, expected 17"},
       {std::string(kGroundTruthRow) + kGroundTruthRow, ":1: ", "missing header line"}},
      dir.File("gt.csv"), [](const std::string& p) { return ReadEurocGroundTruth(p).status(); });
}

TEST(HeaderVariants, ImuLogsOfOtherToolsAreRead) {
  ScratchDir dir;
  const std::string rows = "1000,0.1,0.2,0.3,1,2,9.81\n2000,0.1,0.2,0.3,1,2,9.81\n";
  for (const std::string& header :
       {std::string("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
                    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]"),
        std::string("timestamp,omega_x,omega_y,omega_z,alpha_x,alpha_y,alpha_z"),  // Kalibr
        std::string("#time(ns),wx,wy,wz,ax,ay,az"),
        std::string("# timestamp [ns], gyro_x [rad/s], gyro_y [rad/s], gyro_z [rad/s], acc_x [m/s^2], acc_y [m/s^2], "
                    "acc_z [m/s^2]")}) {
    WriteText(dir.File("imu.csv"), header + "\n" + rows);
    std::vector<std::string> warnings;
    const StatusOr<std::vector<ImuSample>> imu = ReadImuCsv(dir.File("imu.csv"), &warnings);
    ASSERT_TRUE(imu.ok()) << header << "\n" << imu.status().message();
    EXPECT_TRUE(warnings.empty()) << warnings.front();
    ASSERT_EQ(imu.value().size(), 2u);
    EXPECT_EQ(imu.value()[1].omega_b.z(), 0.3);
    EXPECT_EQ(imu.value()[1].f_b.z(), 9.81);
  }
  ExpectRejected({{"#time(ns),wx [deg/s],wy,wz,ax,ay,az\n" + rows, ":1: ",
                   "column 2 (w_RS_S_x [rad s^-1]): header 'wx [deg/s]' states the unit 'deg/s'; the angular rate x "
                   "is in rad/s"},
                  {"#time(ns),wx,wy,wz,ax [g],ay,az\n" + rows, ":1: ",
                   "column 5 (a_RS_S_x [m s^-2]): header 'ax [g]' states the unit 'g'; the specific force x is in "
                   "m/s^2"},
                  {"#time(ns),wx,wy,wz,az,ay,ax\n" + rows, ":1: ",
                   "column 5 (a_RS_S_x [m s^-2]): header names 'az', the specific force z; column 5 is the specific "
                   "force x"}},
                 dir.File("imu.csv"), [](const std::string& p) { return ReadImuCsv(p).status(); });
}

TEST(HeaderVariants, NamesThatCannotBePlacedAreReadByPositionWithAWarning) {
  ScratchDir dir;
  WriteText(dir.File("imu.csv"), "#t,gx,gy,gz,foo,bar,baz\n1000,0.1,0.2,0.3,1,2,9.81\n2000,0,0,0,0,0,9.81\n");
  std::vector<std::string> warnings;
  const StatusOr<std::vector<ImuSample>> imu = ReadImuCsv(dir.File("imu.csv"), &warnings);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  EXPECT_EQ(imu.value()[0].f_b.x(), 1.0);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0], dir.File("imu.csv") + ":1: column 5 (a_RS_S_x [m s^-2]): cannot place the header name "
                                               "'foo'; read by its position as the specific force x");
}

}  // namespace
}  // namespace obslam
