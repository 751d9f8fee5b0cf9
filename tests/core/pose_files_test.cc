// The pose files: TUM trajectories and EuRoC ground truth, and the real
// EuRoC files (V1_02_medium, first 40 s) read unchanged. Round trips are exact
// and the written text is a fixed point; bad files are rejected naming file,
// line and column.

#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "test_utils.h"
#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/tum_io.h"

namespace obslam {
namespace {

using testing::BadInput;
using testing::ExpectRejected;
using testing::RandomRotation;
using testing::RandomTimes;
using testing::RandomVector;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

TEST(Tum, RoundTripIsExact) {
  ScratchDir dir;
  std::mt19937 rng(4);
  std::vector<StampedPose> poses;
  for (TimeNs t : RandomTimes(&rng, 300, 0))
    poses.push_back({t, RandomVector(&rng, 1e7), RandomRotation(&rng)});
  poses.push_back(
      {4'611'686'017'999'999'999, Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond::Identity()});
  ASSERT_TRUE(WriteTum(dir.File("t.tum"), poses).ok());
  const std::vector<StampedPose> read = ReadTum(dir.File("t.tum")).value();
  ASSERT_EQ(read.size(), poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_EQ(read[k].t_ns, poses[k].t_ns);
    EXPECT_EQ(read[k].p_n, poses[k].p_n);
    EXPECT_EQ(read[k].q_nb.coeffs(), poses[k].q_nb.coeffs()) << "row " << k;
  }
  ASSERT_TRUE(WriteTum(dir.File("again.tum"), read).ok());
  EXPECT_EQ(ReadText(dir.File("again.tum")), ReadText(dir.File("t.tum")));
  const std::string text = ReadText(dir.File("t.tum"));
  EXPECT_NE(text.find("\n4611686017.999999999 1 2 3 0 0 0 1\n"), std::string::npos);
}

TEST(Tum, TimesConvertExactlyFromText) {
  ScratchDir dir;
  const std::vector<std::pair<std::string, TimeNs>> cases = {
      {"1403715524.922140000", 1403715524922140000},
      {"1403715524.92214", 1403715524922140000},
      {"12.5", 12'500'000'000},
      {"7", 7'000'000'000},
      {"0.000000001", 1},
      {"1.0000000005", 1'000'000'001},  // past 9 decimals: nearest, ties up
      {"1.00000000049999", 1'000'000'000},
      {"1.9999999999", 2'000'000'000},
      {"1.403636580013555527e+09", FromSeconds(1.403636580013555527e+09)},
  };
  for (const auto& [text, ns] : cases) {
    WriteText(dir.File("t.tum"), "# a comment\n\t" + text + "  1 2 3\t0 0 0 1 \n");
    const StatusOr<std::vector<StampedPose>> poses = ReadTum(dir.File("t.tum"));
    ASSERT_TRUE(poses.ok()) << poses.status().message();
    EXPECT_EQ(poses.value()[0].t_ns, ns) << text;
  }
}

TEST(Tum, NormalisesNearUnitQuaternionsAndRejectsBadFiles) {
  ScratchDir dir;
  WriteText(dir.File("t.tum"), "0 1 2 3 0 0 0.6 0.8004\n");
  const Eigen::Quaterniond q = ReadTum(dir.File("t.tum")).value()[0].q_nb;
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(q.w(), 0.8004 / std::hypot(0.6, 0.8004));
  EXPECT_DOUBLE_EQ(q.z(), 0.6 / std::hypot(0.6, 0.8004));

  const std::string ok = "1.0 0 0 0 0 0 0 1\n";
  const std::vector<BadInput> cases = {
      {ok + "2.0 0 0 0 0 0 0.5 0.5\n", ":2: ",
       "column 5 (qx): the quaternion in columns 5-8 has norm 0.7071067811865476; expected 1"},
      {ok + "1.0 0 0 0 0 0 0 1\n",
       ":2: ", "column 1 (timestamp [s]): repeats the timestamp on line 1"},
      {ok + "# c\n0.5 0 0 0 0 0 0 1\n",
       ":3: ", "column 1 (timestamp [s]): is before the timestamp on line 1"},
      {"-1.5 0 0 0 0 0 0 1\n", ":1: ", "column 1 (timestamp [s]): timestamps must not be negative"},
      {"-1e3 0 0 0 0 0 0 1\n", ":1: ", "column 1 (timestamp [s]): timestamps must not be negative"},
      {"1.2.3 0 0 0 0 0 0 1\n",
       ":1: ", "column 1 (timestamp [s]): expected a time in seconds, got '1.2.3'"},
      {"1. 0 0 0 0 0 0 1\n", ":1: ", "column 1 (timestamp [s]): expected a time in seconds"},
      {"9223372036.0 0 0 0 0 0 0 1\n", ":1: ", "column 1 (timestamp [s]): time out of range"},
      {"1e300 0 0 0 0 0 0 1\n", ":1: ", "column 1 (timestamp [s]): time out of range"},
      {"1,0,0,0,0,0,0,1\n", ":1: ", "expected 8 columns, got 1"},
      {"1 0 0 nan 0 0 0 1\n", ":1: ", "column 4 (tz [m]): must be finite"},
      {"# only comments\n\n", ": ", "no poses"},
      {"", ": ", "no poses"},
  };
  ExpectRejected(cases, dir.File("t.tum"),
                 [](const std::string& p) { return ReadTum(p).status(); });
}

TEST(EurocGroundTruth, RoundTripIsExact) {
  ScratchDir dir;
  std::mt19937 rng(5);
  std::vector<GroundTruthState> states;
  for (TimeNs t : RandomTimes(&rng, 200, 1403715524922140000)) {
    GroundTruthState s;
    s.t_ns = t;
    s.p_n = RandomVector(&rng, 1e7);
    s.q_nb = RandomRotation(&rng);
    s.v_n = RandomVector(&rng, 1e4);
    s.biases = {RandomVector(&rng, 100.0), RandomVector(&rng, 10.0)};
    states.push_back(s);
  }
  ASSERT_TRUE(WriteEurocGroundTruth(dir.File("gt.csv"), states).ok());
  const std::vector<GroundTruthState> read = ReadEurocGroundTruth(dir.File("gt.csv")).value();
  ASSERT_EQ(read.size(), states.size());
  for (std::size_t k = 0; k < states.size(); ++k) {
    EXPECT_EQ(read[k].t_ns, states[k].t_ns);
    EXPECT_EQ(read[k].p_n, states[k].p_n);
    EXPECT_EQ(read[k].q_nb.coeffs(), states[k].q_nb.coeffs());
    EXPECT_EQ(read[k].v_n, states[k].v_n);
    EXPECT_EQ(read[k].biases.accel, states[k].biases.accel);
    EXPECT_EQ(read[k].biases.gyro, states[k].biases.gyro);
  }
  ASSERT_TRUE(WriteEurocGroundTruth(dir.File("again.csv"), read).ok());
  EXPECT_EQ(ReadText(dir.File("again.csv")), ReadText(dir.File("gt.csv")));

  const std::string header =
      ReadText(dir.File("gt.csv")).substr(0, ReadText(dir.File("gt.csv")).find('\n') + 1);
  const std::string row = "1000,1,2,3,1,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0\n";
  const std::vector<BadInput> cases = {
      {header + "1000,1,2,3,0.5,0,0,0,0.1,0.2,0.3,0,0,0,0,0,0\n",
       ":2: ", "column 5 (q_RS_w []): the quaternion in columns 5-8 has norm 0.5"},
      {header + row + row, ":3: ", "column 1 (timestamp): repeats the timestamp on line 2"},
      {header + "1000,1,2,3,1,0,0,0,0.1,0.2,0.3,0,0,0,0,0\n",
       ":2: ", "expected 17 columns, got 16"},
      {header + "1000,1,2,3,1,0,0,0,0.1,0.2,0.3,0,0,0,0,0,z\n",
       ":2: ", "column 17 (b_a_RS_S_z [m s^-2]): expected a number"},
      {"#timestamp [ns],a,b,c,d,e,f\n" + row, ":1: ", "header has 7 columns, expected 17"},
      {header, ": ", "no ground-truth rows"},
  };
  ExpectRejected(cases, dir.File("gt.csv"),
                 [](const std::string& p) { return ReadEurocGroundTruth(p).status(); });
}

// The real EuRoC files (V1_02_medium, first 40 s), read unchanged.
const std::string kEurocDir = testing::SharedDataPath("euroc/V1_02_medium_40s");

TEST(EurocFiles, ReadsTheRealImuLog) {
  if (!std::filesystem::exists(kEurocDir + "/imu0_data.csv")) {
    GTEST_SKIP() << kEurocDir << " is absent";
  }
  std::vector<std::string> warnings;
  const StatusOr<std::vector<ImuSample>> imu = ReadImuCsv(kEurocDir + "/imu0_data.csv", &warnings);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  const std::vector<ImuSample>& s = imu.value();
  ASSERT_EQ(s.size(), 7999u);
  EXPECT_EQ(s[0].t_ns, 1403715523912140000);
  EXPECT_EQ(s[0].omega_b, Eigen::Vector3d(-0.0006981317, 0.0195476876, 0.0767944871));
  EXPECT_EQ(s[0].f_b, Eigen::Vector3d(9.218251, 0.3023717083, -3.1544724167));
  EXPECT_EQ(s[1].t_ns - s[0].t_ns, 5'000'000);  // 200 Hz
  EXPECT_EQ(s.back().f_b.z(), -4.75622525);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

TEST(EurocFiles, ReadsTheRealGroundTruth) {
  if (!std::filesystem::exists(kEurocDir + "/gt0_data.csv")) {
    GTEST_SKIP() << kEurocDir << " is absent";
  }
  const StatusOr<std::vector<GroundTruthState>> gt =
      ReadEurocGroundTruth(kEurocDir + "/gt0_data.csv");
  ASSERT_TRUE(gt.ok()) << gt.status().message();
  const std::vector<GroundTruthState>& s = gt.value();
  ASSERT_EQ(s.size(), 3340u);
  EXPECT_EQ(s[0].t_ns, 1403715524922140000);
  EXPECT_EQ(s[0].p_n, Eigen::Vector3d(0.515292, 1.996597, 0.971028));
  const Eigen::Vector4d wxyz(0.161869, 0.790012, -0.205215, 0.554587);  // file order w x y z
  EXPECT_NEAR(s[0].q_nb.w(), wxyz[0] / wxyz.norm(), 1e-16);
  EXPECT_NEAR(s[0].q_nb.x(), wxyz[1] / wxyz.norm(), 1e-16);
  EXPECT_NEAR(s[0].q_nb.z(), wxyz[3] / wxyz.norm(), 1e-16);
  EXPECT_NEAR(s[0].q_nb.norm(), 1.0, 1e-15);
  EXPECT_EQ(s[0].v_n, Eigen::Vector3d(-0.006748, -0.01478, -0.00455));
  EXPECT_EQ(s[0].biases.gyro, Eigen::Vector3d(-0.002153, 0.020744, 0.075806));
  EXPECT_EQ(s[0].biases.accel, Eigen::Vector3d(-0.013337, 0.103464, 0.093086));
  EXPECT_EQ(s.back().t_ns, 1403715608397140000);
}

}  // namespace
}  // namespace obslam
