#ifndef OBSLAM_CORE_EUROC_GROUNDTRUTH_H_
#define OBSLAM_CORE_EUROC_GROUNDTRUTH_H_

// EuRoC MAV ground truth (mav0/state_groundtruth_estimate0/data.csv): pose,
// velocity and IMU biases of the body (the IMU, frame S) in the world frame R.
//
// The first line is the header, these 17 columns (EuRoC writes a space after
// each comma; without is accepted too; so are other tools' names for the same
// columns in the same order, such as OpenVINS'
// "#time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz", with
// stated units checked: csv_header.h):
//   #timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m],
//    q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [],
//    v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1],
//    b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1],
//    b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]
//   timestamp   int64 nanoseconds, not negative
//   p_RS_R_*    position p_n [m]
//   q_RS_*      unit Hamilton quaternion q_nb, body to world, in the order
//               w x y z (scalar FIRST, unlike TUM files)
//   v_RS_R_*    velocity v_n [m/s]
//   b_w_RS_S_*  gyro bias, body axes [rad/s]        -> biases.gyro
//   b_a_RS_S_*  accelerometer bias, body axes [m/s^2] -> biases.accel
// EuRoC's world frame R is gravity-aligned with z up. Example line:
//   1403715524922140000,0.515292,1.996597,0.971028,0.161869,0.790012,-0.205215,0.554587,
//    -0.006748,-0.01478,-0.00455,-0.002153,0.020744,0.075806,-0.013337,0.103464,0.093086
//
// Rules: at least one row; timestamps strictly increasing; numbers finite; the
// quaternion's norm within 1e-3 of 1 (it is then normalised).

#include <string>
#include <vector>

#include "obslam/core/stamped_pose.h"
#include "obslam/core/status.h"

namespace obslam {

// Warnings (header names it cannot place) are appended to `warnings` if given.
StatusOr<std::vector<GroundTruthState>> ReadEurocGroundTruth(const std::string& path,
                                                             std::vector<std::string>* warnings = nullptr);

// Writes the states in the format above (header as EuRoC writes it), every
// number in the shortest text that reads back exactly. The file is replaced
// atomically.
Status WriteEurocGroundTruth(const std::string& path, const std::vector<GroundTruthState>& states);

}  // namespace obslam

#endif  // OBSLAM_CORE_EUROC_GROUNDTRUTH_H_
