#include "obslam/core/euroc_groundtruth.h"

#include "csv_reader.h"
#include "obslam/core/file_io.h"

namespace obslam {

namespace {

using internal::CsvReader;

constexpr std::size_t kBytesPerLine = 256;

// clang-format off
enum Column : std::size_t {
  kTime,
  kPx, kPy, kPz,
  kQw, kQx, kQy, kQz,
  kVx, kVy, kVz,
  kGyroBiasX, kGyroBiasY, kGyroBiasZ,
  kAccelBiasX, kAccelBiasY, kAccelBiasZ,
};

const std::vector<std::string>& Columns() {
  static const std::vector<std::string> kColumns = {
      "timestamp",
      "p_RS_R_x [m]", "p_RS_R_y [m]", "p_RS_R_z [m]",
      "q_RS_w []", "q_RS_x []", "q_RS_y []", "q_RS_z []",
      "v_RS_R_x [m s^-1]", "v_RS_R_y [m s^-1]", "v_RS_R_z [m s^-1]",
      "b_w_RS_S_x [rad s^-1]", "b_w_RS_S_y [rad s^-1]", "b_w_RS_S_z [rad s^-1]",
      "b_a_RS_S_x [m s^-2]", "b_a_RS_S_y [m s^-2]", "b_a_RS_S_z [m s^-2]"};
  return kColumns;
}
// clang-format on

Eigen::Vector3d Vector(const CsvReader& csv, std::size_t first, const PlausibleRange& range) {
  return {csv.DoubleIn(first, range), csv.DoubleIn(first + 1, range), csv.DoubleIn(first + 2, range)};
}

std::vector<GroundTruthState> Read(const std::string& path) {
  CsvReader csv(path, internal::FieldSeparator::kComma, Columns());
  csv.ReadHeader();
  std::vector<GroundTruthState> states;
  states.reserve(csv.RowsToReserve());
  std::int64_t previous_line = 0;
  while (csv.NextRow()) {
    GroundTruthState s;
    s.t_ns = csv.Timestamp(kTime);
    if (!states.empty() && s.t_ns <= states.back().t_ns) {
      csv.FailColumn(kTime, std::string(s.t_ns == states.back().t_ns ? "repeats" : "is before") +
                                " the timestamp on line " + std::to_string(previous_line) +
                                "; timestamps must be strictly increasing");
    }
    s.p_n = Vector(csv, kPx, plausible::kPosition);
    double q[4] = {csv.Double(kQw), csv.Double(kQx), csv.Double(kQy), csv.Double(kQz)};
    internal::NormalizeQuaternion(csv, kQw, q);
    s.q_nb = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    s.v_n = Vector(csv, kVx, plausible::kVelocity);
    s.biases.gyro = Vector(csv, kGyroBiasX, plausible::kGyroBias);
    s.biases.accel = Vector(csv, kAccelBiasX, plausible::kAccelBias);
    states.push_back(s);
    previous_line = csv.line();
  }
  if (states.empty()) csv.FailFile("no ground-truth rows after the header");
  return states;
}

void AppendVector(const Eigen::Vector3d& v, std::string* out) {
  for (int i = 0; i < 3; ++i) {
    out->push_back(',');
    internal::AppendNumber(v[i], out);
  }
}

}  // namespace

StatusOr<std::vector<GroundTruthState>> ReadEurocGroundTruth(const std::string& path) {
  try {
    return Read(path);
  } catch (const internal::CsvError& e) {
    return Status::Error(e.what());
  }
}

Status WriteEurocGroundTruth(const std::string& path, const std::vector<GroundTruthState>& states) {
  std::string text;
  text.reserve((states.size() + 1) * kBytesPerLine);
  internal::AppendHeader(Columns(), ", ", &text);
  for (const GroundTruthState& s : states) {
    internal::AppendInteger(s.t_ns, &text);
    AppendVector(s.p_n, &text);
    for (double c : {s.q_nb.w(), s.q_nb.x(), s.q_nb.y(), s.q_nb.z()}) {
      text.push_back(',');
      internal::AppendNumber(c, &text);
    }
    AppendVector(s.v_n, &text);
    AppendVector(s.biases.gyro, &text);
    AppendVector(s.biases.accel, &text);
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace obslam
