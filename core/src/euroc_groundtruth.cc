#include "obslam/core/euroc_groundtruth.h"

#include "csv_header.h"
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

// The header names other tools write for these columns (csv_header.h):
// OpenVINS' "#time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz".
const std::vector<internal::ColumnNames>& HeaderVariants() {
  using internal::Spellings;
  const std::vector<std::string> p = {"prsr", "p", "pos", "position", "t", ""};
  const std::vector<std::string> q = {"qrs", "q", "quat", "quaternion", "orientation", "rot", ""};
  const std::vector<std::string> v = {"vrsr", "v", "vel", "velocity"};
  const std::vector<std::string> bw = {"bwrss", "bw", "bg", "bgyro", "bgyr", "bomega", "gyrobias", "biasgyro", "biasw"};
  const std::vector<std::string> ba = {"barss", "ba", "bacc", "baccel", "accbias", "accelbias", "biasacc", "biasa"};
  const std::vector<std::string> m = {"m"}, mps = {"m/s", "ms^-1"}, rate = {"rad/s", "rads^-1"},
                                 force = {"m/s^2", "ms^-2", "m/s2"}, none = {};
  static const std::vector<internal::ColumnNames> kVariants = {
      {"the timestamp", {"timestamp", "time", "t", "stamp", "ts"}, {"ns"}},
      {"the position x", Spellings(p, "x"), m},
      {"the position y", Spellings(p, "y"), m},
      {"the position z", Spellings(p, "z"), m},
      {"the quaternion's w", Spellings(q, "w"), none},
      {"the quaternion's x", Spellings(q, "x"), none},
      {"the quaternion's y", Spellings(q, "y"), none},
      {"the quaternion's z", Spellings(q, "z"), none},
      {"the velocity x", Spellings(v, "x"), mps},
      {"the velocity y", Spellings(v, "y"), mps},
      {"the velocity z", Spellings(v, "z"), mps},
      {"the gyro bias x", Spellings(bw, "x"), rate},
      {"the gyro bias y", Spellings(bw, "y"), rate},
      {"the gyro bias z", Spellings(bw, "z"), rate},
      {"the accelerometer bias x", Spellings(ba, "x"), force},
      {"the accelerometer bias y", Spellings(ba, "y"), force},
      {"the accelerometer bias z", Spellings(ba, "z"), force}};
  return kVariants;
}

Eigen::Vector3d Vector(const CsvReader& csv, std::size_t first, const PlausibleRange& range) {
  return {csv.DoubleIn(first, range), csv.DoubleIn(first + 1, range), csv.DoubleIn(first + 2, range)};
}

std::vector<GroundTruthState> Read(const std::string& path, std::vector<std::string>* warnings) {
  CsvReader csv(path, internal::FieldSeparator::kComma, Columns());
  internal::CheckHeaderVariant(&csv, HeaderVariants(),
                               "EuRoC's order: timestamp, position x y z, quaternion w x y z, velocity x y z, "
                               "gyro bias x y z, accelerometer bias x y z",
                               warnings);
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

StatusOr<std::vector<GroundTruthState>> ReadEurocGroundTruth(const std::string& path,
                                                             std::vector<std::string>* warnings) {
  try {
    return Read(path, warnings);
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
