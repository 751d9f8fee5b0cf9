#include "obslam/core/trajectory_estimate.h"

#include <cmath>
#include <filesystem>

#include <Eigen/Geometry>

#include "csv_reader.h"
#include "obslam/core/file_io.h"
#include "obslam/core/landmarks_csv.h"
#include "obslam/core/tum_io.h"

namespace obslam {

namespace {

std::string StdOverTime(const TrajectoryEstimate& e) {
  std::string out =
      "#timestamp [ns],sigma_px [m],sigma_py [m],sigma_pz [m],sigma_vx [m s^-1],sigma_vy [m s^-1],"
      "sigma_vz [m s^-1],sigma_psi_x [rad],sigma_psi_y [rad],sigma_psi_z [rad]\n";
  for (std::size_t k = 0; k < e.covariances.size(); ++k) {
    internal::AppendInteger(e.t_ns[k], &out);
    for (int i = 0; i < 9; ++i) {
      out += ',';
      internal::AppendNumber(std::sqrt(std::max(0.0, e.covariances[k](i, i))), &out);
    }
    out += '\n';
  }
  return out;
}

std::string LandmarkStd(const TrajectoryEstimate& e) {
  std::string out = "#id,sigma_x [m],sigma_y [m],sigma_z [m]\n";
  for (std::size_t l = 0; l < e.landmark_covariances.size(); ++l) {
    internal::AppendInteger(e.landmarks[l].id, &out);
    for (int i = 0; i < 3; ++i) {
      out += ',';
      internal::AppendNumber(std::sqrt(std::max(0.0, e.landmark_covariances[l](i, i))), &out);
    }
    out += '\n';
  }
  return out;
}

std::string BiasesOverTime(const TrajectoryEstimate& e) {
  const bool with_std = !e.bias_covariances.empty();
  std::string out =
      "#timestamp [ns],b_a_x [m s^-2],b_a_y [m s^-2],b_a_z [m s^-2],b_g_x [rad s^-1],b_g_y [rad s^-1],"
      "b_g_z [rad s^-1]";
  if (with_std) {
    out += ",sigma_b_a_x [m s^-2],sigma_b_a_y [m s^-2],sigma_b_a_z [m s^-2],sigma_b_g_x [rad s^-1],"
           "sigma_b_g_y [rad s^-1],sigma_b_g_z [rad s^-1]";
  }
  out += '\n';
  for (std::size_t k = 0; k < e.biases.size(); ++k) {
    internal::AppendInteger(e.t_ns[k], &out);
    Eigen::Matrix<double, 6, 1> b;
    b << e.biases[k].accel, e.biases[k].gyro;
    for (int i = 0; i < 6; ++i) {
      out += ',';
      internal::AppendNumber(b(i), &out);
    }
    for (int i = 0; with_std && i < 6; ++i) {
      out += ',';
      internal::AppendNumber(std::sqrt(std::max(0.0, e.bias_covariances[k](i, i))), &out);
    }
    out += '\n';
  }
  return out;
}

}  // namespace

Status WriteEstimateFolder(OutputFolder* folder, const TrajectoryEstimate& e, const std::string& summary_json) {
  return folder->Commit([&](const std::string& staging) {
    const auto in = [&staging](const char* name) { return (std::filesystem::path(staging) / name).string(); };
    std::vector<StampedPose> poses;
    for (std::size_t k = 0; k < e.states.size(); ++k) {
      poses.push_back({e.t_ns[k], e.states[k].p_n, Eigen::Quaterniond(e.states[k].C_nb).normalized()});
    }
    Status s = WriteTum(in("trajectory.tum"), poses);
    if (s.ok()) s = WriteLandmarksCsv(in("landmarks.csv"), e.landmarks);
    if (s.ok() && !e.covariances.empty()) s = WriteFileAtomically(in("std_over_time.csv"), StdOverTime(e));
    if (s.ok() && !e.landmark_covariances.empty()) s = WriteFileAtomically(in("landmarks_std.csv"), LandmarkStd(e));
    if (s.ok() && !e.biases.empty()) s = WriteFileAtomically(in("biases.csv"), BiasesOverTime(e));
    if (s.ok()) s = WriteFileAtomically(in(kSummaryFile), summary_json);
    return s;
  });
}

}  // namespace obslam
