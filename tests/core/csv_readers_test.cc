// The sensor logs and the map: imu.csv, observations.csv, landmarks.csv.
// Round trips are exact and the written text is a fixed point; bad files are
// rejected naming file, line and column.

#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/landmarks_csv.h"
#include "obslam/core/observations_csv.h"
#include "obslam/core/position_fixes_csv.h"

namespace obslam {
namespace {

using testing::BadInput;
using testing::ExpectRejected;
using testing::RandomTimes;
using testing::RandomDouble;
using testing::RandomVector;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

constexpr double kPi = 3.14159265358979323846;
using testing::kImuHeader;

TEST(ImuCsv, RoundTripIsExactAndTextIsAFixedPoint) {
  ScratchDir dir;
  std::mt19937 rng(1);
  const std::vector<TimeNs> times = RandomTimes(&rng, 500, 1403715523912140000);
  std::vector<ImuSample> samples;
  for (TimeNs t : times) samples.push_back({t, RandomVector(&rng, 100.0), RandomVector(&rng, 1e3)});
  ASSERT_TRUE(WriteImuCsv(dir.File("imu.csv"), samples).ok());
  const std::vector<ImuSample> read = ReadImuCsv(dir.File("imu.csv")).value();
  ASSERT_EQ(read.size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(read[k].t_ns, samples[k].t_ns);
    EXPECT_EQ(read[k].omega_b, samples[k].omega_b) << "row " << k;
    EXPECT_EQ(read[k].f_b, samples[k].f_b) << "row " << k;
  }
  ASSERT_TRUE(WriteImuCsv(dir.File("again.csv"), read).ok());
  EXPECT_EQ(ReadText(dir.File("again.csv")), ReadText(dir.File("imu.csv")));
  EXPECT_EQ(ReadText(dir.File("imu.csv")).rfind(kImuHeader, 0), 0u);
}

TEST(ImuCsv, AcceptsEurocSpacingCrLfAndBlankLines) {
  ScratchDir dir;
  WriteText(dir.File("imu.csv"),
            "#timestamp [ns], w_RS_S_x [rad s^-1], w_RS_S_y [rad s^-1], w_RS_S_z [rad s^-1], "
            "a_RS_S_x [m s^-2], a_RS_S_y [m s^-2], a_RS_S_z [m s^-2]\r\n"
            "1000, 0.5, -1e-3, 2, 9.81, 0, -0\r\n\r\n"
            "2000,1,2,3,4,5,6");
  const std::vector<ImuSample> s = ReadImuCsv(dir.File("imu.csv")).value();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].t_ns, 1000);
  EXPECT_EQ(s[0].omega_b, Eigen::Vector3d(0.5, -1e-3, 2));
  EXPECT_EQ(s[0].f_b, Eigen::Vector3d(9.81, 0, 0));
  EXPECT_EQ(s[1].f_b, Eigen::Vector3d(4, 5, 6));
}

TEST(ImuCsv, GapsAreWarningsNamingBothLines) {
  ScratchDir dir;
  std::string text = kImuHeader;
  for (TimeNs t : {0, 10, 20, 30, 65, 75, 85}) text += std::to_string(t) + ",0,0,0,0,0,9.81\n";
  WriteText(dir.File("imu.csv"), text);
  std::vector<std::string> warnings;
  ASSERT_TRUE(ReadImuCsv(dir.File("imu.csv"), &warnings).ok());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(
      warnings[0].rfind(dir.File("imu.csv") + ":6: gap of 3.5e-08 s since the sample on line 5", 0),
      0u)
      << warnings[0];
  EXPECT_NE(warnings[0].find("median interval 1e-08 s"), std::string::npos) << warnings[0];
  EXPECT_TRUE(ReadImuCsv(dir.File("imu.csv")).ok());  // no warnings requested
}

TEST(ImuCsv, BadFilesNameFileLineAndColumn) {
  ScratchDir dir;
  const std::string header = kImuHeader;
  const std::string row2 = "1000,0.1,0.2,0.3,1,2,9.81\n";
  const std::vector<BadInput> cases = {
      {"", ": ", "empty file; expected the header line '#timestamp [ns],w_RS_S_x"},
      {"  \n\n", ": ", "empty file"},
      {row2 + row2, ":1: ", "missing header line"},
      // Specific force before angular rate: another order, refused (header
      // variants of the same order are accepted, header_variants_test.cc).
      {"#timestamp [ns],a_x,a_y,a_z,w_x,w_y,w_z\n" + row2, ":1: ",
       "column 2 (w_RS_S_x [rad s^-1]): header names 'a_x', the specific force x; column 2 is the angular rate x"},
      {"#timestamp [ns],w_RS_S_x [rad s^-1]\n" + row2, ":1: ", "header has 2 columns, expected 7"},
      {header + row2 + "2000,1,2,3,4,5\n", ":3: ", "expected 7 columns, got 6"},
      {header + row2 + "2000,1,2,3,4,5,6,\n", ":3: ", "expected 7 columns, got 8"},
      {header + "1000,0.1,abc,0.3,1,2,9.81\n",
       ":2: ", "column 3 (w_RS_S_y [rad s^-1]): expected a number, got 'abc'"},
      {header + "1000,0.1,0.2,nan,1,2,9.81\n",
       ":2: ", "column 4 (w_RS_S_z [rad s^-1]): must be finite, got 'nan'"},
      {header + "1000,0.1,0.2,0.3,-inf,2,9.81\n",
       ":2: ", "column 5 (a_RS_S_x [m s^-2]): must be finite"},
      {header + "1000,0.1,0.2,0.3,1,2.5x,9.81\n",
       ":2: ", "column 6 (a_RS_S_y [m s^-2]): expected a number, got '2.5x'"},
      {header + "1000,0.1,0.2,0.3,1,2,1e999\n",
       ":2: ", "column 7 (a_RS_S_z [m s^-2]): number out of range"},
      {header + "1000,,0.2,0.3,1,2,9.81\n",
       ":2: ", "column 2 (w_RS_S_x [rad s^-1]): expected a number, got ''"},
      {header + "1000.5,0.1,0.2,0.3,1,2,9.81\n",
       ":2: ", "column 1 (timestamp [ns]): expected an integer, got '1000.5'"},
      {header + "99999999999999999999,0,0,0,0,0,0\n",
       ":2: ", "column 1 (timestamp [ns]): integer out of range"},
      {header + "-5,0,0,0,0,0,0\n" + row2,
       ":2: ", "column 1 (timestamp [ns]): timestamps must not be negative"},
      {header + row2 + row2, ":3: ", "column 1 (timestamp [ns]): repeats the timestamp on line 2"},
      {header + row2 + "\n999,0,0,0,0,0,0\n",
       ":4: ", "column 1 (timestamp [ns]): is before the timestamp on line 2"},
      {header + row2, ": ", "needs at least 2 samples, got 1"},
      {header, ": ", "needs at least 2 samples, got 0"},
  };
  ExpectRejected(cases, dir.File("imu.csv"),
                 [](const std::string& p) { return ReadImuCsv(p).status(); });
  const Status missing = ReadImuCsv(dir.File("none.csv")).status();
  EXPECT_EQ(missing.message(), dir.File("none.csv") + ": cannot open: No such file or directory");
  EXPECT_EQ(ReadImuCsv(dir.path()).status().message(), dir.path() + ": is a directory, not a file");
}

std::vector<Observation> RandomObservations(CameraModel model, std::mt19937* rng) {
  std::vector<Observation> obs;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  TimeNs t = 0;
  for (int epoch = 0; epoch < 100; ++epoch) {
    t += 1 + static_cast<TimeNs>((*rng)() % 40'000'000);
    for (int id = 0; id < 1 + epoch % 4; ++id) {
      Observation o{t, id * 7, RandomVector(rng, 1e7)};
      if (model == CameraModel::kRangeBearingElevation) {
        o.z = {std::abs(o.z[0]), (2.0 * unit(*rng) - 1.0) * kPi, (unit(*rng) - 0.5) * kPi};
      }
      obs.push_back(o);
    }
  }
  if (model == CameraModel::kRangeBearingElevation) {  // the edges are valid
    obs.push_back({t + 1, 0, {0.0, kPi, kPi / 2.0}});
    obs.push_back({t + 1, 7, {1e7, -kPi, -kPi / 2.0}});
  }
  return obs;
}

TEST(ObservationsCsv, RoundTripIsExactForBothModels) {
  ScratchDir dir;
  std::mt19937 rng(2);
  for (CameraModel model : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
    const std::vector<Observation> obs = RandomObservations(model, &rng);
    ASSERT_TRUE(WriteObservationsCsv(dir.File("obs.csv"), model, obs).ok());
    const std::set<int> ids = {0, 7, 14, 21};
    const StatusOr<std::vector<Observation>> read =
        ReadObservationsCsv(dir.File("obs.csv"), model, &ids);
    ASSERT_TRUE(read.ok()) << read.status().message();
    ASSERT_EQ(read.value().size(), obs.size());
    for (std::size_t k = 0; k < obs.size(); ++k) {
      EXPECT_EQ(read.value()[k].t_ns, obs[k].t_ns);
      EXPECT_EQ(read.value()[k].landmark_id, obs[k].landmark_id);
      EXPECT_EQ(read.value()[k].z, obs[k].z) << "row " << k;
    }
    ASSERT_TRUE(WriteObservationsCsv(dir.File("again.csv"), model, read.value()).ok());
    EXPECT_EQ(ReadText(dir.File("again.csv")), ReadText(dir.File("obs.csv")));
  }
  ASSERT_TRUE(WriteObservationsCsv(dir.File("empty.csv"), CameraModel::kRelativePosition, {}).ok());
  EXPECT_EQ(ReadText(dir.File("empty.csv")), "#timestamp [ns],landmark_id,x [m],y [m],z [m]\n");
  EXPECT_TRUE(
      ReadObservationsCsv(dir.File("empty.csv"), CameraModel::kRelativePosition).value().empty());
}

TEST(ObservationsCsv, BadFilesNameFileLineAndColumn) {
  ScratchDir dir;
  const std::string rp = "#timestamp [ns],landmark_id,x [m],y [m],z [m]\n";
  const std::string rbe = "#timestamp [ns],landmark_id,range [m],bearing [rad],elevation [rad]\n";
  const std::string row = "100,1,10,0.5,-0.5\n";
  const std::set<int> ids = {1, 2};
  const std::vector<BadInput> rbe_cases = {
      {rp + row, ":1: ",
       "the header is that of relative_position observations, but the camera model is "
       "range_bearing_elevation"},
      {rbe + row + "100,3,10,0.5,-0.5\n", ":3: ", "column 2 (landmark_id): unknown landmark id 3"},
      {rbe + row + "100,-2,10,0.5,-0.5\n",
       ":3: ", "column 2 (landmark_id): landmark ids must not be negative"},
      {rbe + row + "100,1.5,10,0.5,-0.5\n",
       ":3: ", "column 2 (landmark_id): expected an integer, got '1.5'"},
      {rbe + row + "100,3000000000,10,0.5,-0.5\n",
       ":3: ", "column 2 (landmark_id): integer out of range"},
      {rbe + row + "100,2,1,0,0\n100,1,1,0,0\n",
       ":4: ", "column 2 (landmark_id): landmark 1 is already observed at this time on line 2"},
      {rbe + row + "99,2,10,0.5,-0.5\n",
       ":3: ", "column 1 (timestamp [ns]): is before the timestamp on line 2"},
      {rbe + "100,1,-1e-9,0.5,-0.5\n",
       ":2: ", "column 3 (range [m]): range must not be negative, got '-1e-9'"},
      {rbe + "100,1,10,3.1416,-0.5\n",
       ":2: ", "column 4 (bearing [rad]): bearing must be in [-pi, pi], got '3.1416'"},
      {rbe + "100,1,10,0.5,-1.5708\n",
       ":2: ", "column 5 (elevation [rad]): elevation must be in [-pi/2, pi/2]"},
      {rbe + "100,1,10,0.5\n", ":2: ", "expected 5 columns, got 4"},
      {rbe + "100,1,10,0.5,inf\n", ":2: ", "column 5 (elevation [rad]): must be finite"},
      {"", ": ", "empty file; expected the header line '#timestamp [ns],landmark_id,range [m]"},
  };
  ExpectRejected(rbe_cases, dir.File("obs.csv"), [&ids](const std::string& p) {
    return ReadObservationsCsv(p, CameraModel::kRangeBearingElevation, &ids).status();
  });
  const std::vector<BadInput> rp_cases = {
      {rbe + row, ":1: ",
       "the header is that of range_bearing_elevation observations, but the camera model is "
       "relative_position"},
      {rp + "100,1,10,nan,1\n", ":2: ", "column 4 (y [m]): must be finite"},
      {rp + "-1,1,10,0,1\n", ":2: ", "column 1 (timestamp [ns]): timestamps must not be negative"},
  };
  ExpectRejected(rp_cases, dir.File("obs.csv"), [](const std::string& p) {
    return ReadObservationsCsv(p, CameraModel::kRelativePosition).status();
  });
  // Without a landmark list any id >= 0 is accepted; negative ranges are fine
  // for relative_position.
  WriteText(dir.File("obs.csv"), rp + "100,99,-10,0,1\n100,1,10,0,1\n");
  EXPECT_EQ(ReadObservationsCsv(dir.File("obs.csv"), CameraModel::kRelativePosition).value().size(),
            2u);
}

TEST(LandmarksCsv, RoundTripAndBadFiles) {
  ScratchDir dir;
  std::mt19937 rng(3);
  std::vector<LandmarkSpec> landmarks;
  for (int i = 0; i < 50; ++i) landmarks.push_back({3 * i + 1, RandomVector(&rng, 1e7), i % 3 == 0});
  ASSERT_TRUE(WriteLandmarksCsv(dir.File("lm.csv"), landmarks).ok());
  const std::vector<LandmarkSpec> read = ReadLandmarksCsv(dir.File("lm.csv")).value();
  ASSERT_EQ(read.size(), landmarks.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].id, landmarks[i].id);
    EXPECT_EQ(read[i].m_n, landmarks[i].m_n);
    EXPECT_EQ(read[i].known, landmarks[i].known);
  }
  ASSERT_TRUE(WriteLandmarksCsv(dir.File("again.csv"), read).ok());
  EXPECT_EQ(ReadText(dir.File("again.csv")), ReadText(dir.File("lm.csv")));

  const std::string header = "#id,x [m],y [m],z [m],known\n";
  const std::vector<BadInput> cases = {
      {header + "1,0,10,0,0\n2,1,1,1,1\n2,5,5,5,0\n",
       ":4: ", "column 1 (id): duplicate landmark id 2 (first on line 3)"},
      {header + "1,0,10,0,2\n", ":2: ", "column 5 (known): expected 0 or 1, got '2'"},
      {header + "1,0,10,0,true\n", ":2: ", "column 5 (known): expected 0 or 1, got 'true'"},
      {header + "-1,0,10,0,0\n", ":2: ", "column 1 (id): landmark ids must not be negative"},
      {header + "1,0,x,0,0\n", ":2: ", "column 3 (y [m]): expected a number, got 'x'"},
      {header + "1,0,10,0\n", ":2: ", "expected 5 columns, got 4"},
      {"#id,x,y,z,known\n", ":1: ", "column 2 (x [m]): header names 'x'"},
  };
  ExpectRejected(cases, dir.File("lm.csv"),
                 [](const std::string& p) { return ReadLandmarksCsv(p).status(); });
}

TEST(PositionFixesCsv, RoundTripAndBadFiles) {
  ScratchDir dir;
  std::mt19937 rng(5);
  std::vector<PositionFix> fixes;
  const std::vector<TimeNs> times = RandomTimes(&rng, 40, 1'000'000'000);
  for (TimeNs t : times) fixes.push_back({t, RandomVector(&rng, 1e7), 0.1 + std::abs(RandomDouble(&rng))});
  ASSERT_TRUE(WritePositionFixesCsv(dir.File("gps.csv"), fixes).ok());
  const std::vector<PositionFix> read = ReadPositionFixesCsv(dir.File("gps.csv")).value();
  ASSERT_EQ(read.size(), fixes.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].t_ns, fixes[i].t_ns);
    EXPECT_EQ(read[i].p_n, fixes[i].p_n);
    EXPECT_EQ(read[i].sigma, fixes[i].sigma);
  }
  ASSERT_TRUE(WritePositionFixesCsv(dir.File("again.csv"), read).ok());
  EXPECT_EQ(ReadText(dir.File("again.csv")), ReadText(dir.File("gps.csv")));

  const std::string header = "#timestamp [ns],x [m],y [m],z [m],sigma [m]\n";
  const std::vector<BadInput> cases = {
      {header + "100,0,0,0,1\n100,1,1,1,1\n", ":3: ", "column 1 (timestamp [ns]): duplicates the timestamp on line 2"},
      {header + "200,0,0,0,1\n100,1,1,1,1\n", ":3: ", "column 1 (timestamp [ns]): is before the timestamp on line 2"},
      {header + "100,0,0,0,0\n", ":2: ", "column 5 (sigma [m]): must be > 0, got '0'"},
      {header + "100,0,0,0,-1\n", ":2: ", "column 5 (sigma [m]): must be > 0"},
      {header + "100,0,nan,0,1\n", ":2: ", "column 3 (y [m])"},
      {header + "-5,0,0,0,1\n", ":2: ", "column 1 (timestamp [ns]): timestamps must not be negative"},
      {header + "100,0,0,0\n", ":2: ", "expected 5 columns, got 4"},
  };
  ExpectRejected(cases, dir.File("gps.csv"), [](const std::string& p) { return ReadPositionFixesCsv(p).status(); });
}

}  // namespace
}  // namespace obslam
