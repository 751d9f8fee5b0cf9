// Randomised corruption of valid files, per reader: no mutation may crash a
// reader (the suite runs under AddressSanitizer and UBSan in CI), every
// rejection names the file first, escapes what it quotes and stays short, and
// whatever is accepted keeps the format's guarantees — including the
// plausible ranges (plausible_ranges.h) against absurd numbers and binary
// bytes (CorruptHarder). Output folders are fuzzed through their marker: no
// corruption makes a run delete a file it did not write.

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "io_test_utils.h"
#include "test_utils.h"
#include "obslam/core/dataset_io.h"
#include "obslam/core/euroc_groundtruth.h"
#include "obslam/core/imu_csv.h"
#include "obslam/core/file_io.h"
#include "obslam/core/landmarks_csv.h"
#include "obslam/core/observations_csv.h"
#include "obslam/core/output_folder.h"
#include "obslam/core/plausible_ranges.h"
#include "obslam/core/position_fixes_csv.h"
#include "obslam/core/scenario_loader.h"
#include "obslam/core/tum_io.h"

namespace obslam {
namespace {

using testing::CorruptHarder;
using testing::FuzzReader;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

constexpr int kTrials = 400;

TEST(FileFuzz, ImuCsv) {
  ScratchDir dir;
  std::vector<ImuSample> samples;
  for (int k = 0; k < 12; ++k) {
    samples.push_back({1403715523912140000 + 5'000'000 * k,
                       {0.01 * k, -0.02, 0.0767944871},
                       {9.218251, 0.3, -3.15 + k}});
  }
  ASSERT_TRUE(WriteImuCsv(dir.File("valid.csv"), samples).ok());
  std::vector<std::string> warnings;
  const int accepted = FuzzReader(ReadText(dir.File("valid.csv")), dir.File("imu.csv"), kTrials, 21,
                                  [&warnings](const std::string& path) {
                                    const StatusOr<std::vector<ImuSample>> imu =
                                        ReadImuCsv(path, &warnings);
                                    if (!imu.ok()) return imu.status();
                                    EXPECT_GE(imu.value().size(), 2u);
                                    for (std::size_t k = 1; k < imu.value().size(); ++k) {
                                      EXPECT_GT(imu.value()[k].t_ns, imu.value()[k - 1].t_ns);
                                      EXPECT_TRUE(imu.value()[k].f_b.allFinite());
                                    }
                                    return Status::Ok();
                                  });
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, kTrials);
  for (const std::string& w : warnings) EXPECT_EQ(w.rfind(dir.File("imu.csv"), 0), 0u) << w;
}

TEST(FileFuzz, ObservationsCsv) {
  ScratchDir dir;
  const std::set<int> ids = {1, 2, 3};
  for (CameraModel model : {CameraModel::kRelativePosition, CameraModel::kRangeBearingElevation}) {
    std::vector<Observation> obs;
    for (int k = 0; k < 6; ++k) {
      for (int id : {1, 3}) obs.push_back({40'000'000 * k, id, {100.5 + k, 0.25 * id, -1.25}});
    }
    ASSERT_TRUE(WriteObservationsCsv(dir.File("valid.csv"), model, obs).ok());
    const int accepted = FuzzReader(ReadText(dir.File("valid.csv")), dir.File("obs.csv"), kTrials,
                                    22, [model, &ids](const std::string& path) {
                                      const StatusOr<std::vector<Observation>> read =
                                          ReadObservationsCsv(path, model, &ids);
                                      if (!read.ok()) return read.status();
                                      for (std::size_t k = 1; k < read.value().size(); ++k) {
                                        EXPECT_GE(read.value()[k].t_ns, read.value()[k - 1].t_ns);
                                        EXPECT_EQ(ids.count(read.value()[k].landmark_id), 1u);
                                      }
                                      return Status::Ok();
                                    });
    EXPECT_GT(accepted, 0);
    EXPECT_LT(accepted, kTrials);
  }
}

TEST(FileFuzz, LandmarksCsv) {
  ScratchDir dir;
  std::vector<LandmarkSpec> landmarks;
  for (int i = 0; i < 10; ++i)
    landmarks.push_back({i * 3, {0.5 * i, 10.0 - i, -1e-3 * i}, i % 2 == 0});
  ASSERT_TRUE(WriteLandmarksCsv(dir.File("valid.csv"), landmarks).ok());
  const int accepted = FuzzReader(ReadText(dir.File("valid.csv")), dir.File("lm.csv"), kTrials, 23,
                                  [](const std::string& path) {
                                    const StatusOr<std::vector<LandmarkSpec>> read =
                                        ReadLandmarksCsv(path);
                                    if (!read.ok()) return read.status();
                                    std::set<int> seen;
                                    for (const LandmarkSpec& lm : read.value()) {
                                      EXPECT_GE(lm.id, 0);
                                      EXPECT_TRUE(seen.insert(lm.id).second);
                                    }
                                    return Status::Ok();
                                  });
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, kTrials);
}

TEST(FileFuzz, PositionFixesCsv) {
  ScratchDir dir;
  std::vector<PositionFix> fixes;
  for (int k = 0; k < 10; ++k) fixes.push_back({1'000'000'000LL * k, {0.5 * k, 10.0 - k, 100.25}, 0.5});
  ASSERT_TRUE(WritePositionFixesCsv(dir.File("valid.csv"), fixes).ok());
  const int accepted = FuzzReader(ReadText(dir.File("valid.csv")), dir.File("gps.csv"), kTrials, 24,
                                  [](const std::string& path) {
                                    const StatusOr<std::vector<PositionFix>> read = ReadPositionFixesCsv(path);
                                    if (!read.ok()) return read.status();
                                    for (std::size_t k = 1; k < read.value().size(); ++k) {
                                      EXPECT_GT(read.value()[k].t_ns, read.value()[k - 1].t_ns);
                                    }
                                    for (const PositionFix& f : read.value()) EXPECT_GT(f.sigma, 0.0);
                                    return Status::Ok();
                                  });
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, kTrials);
}

TEST(FileFuzz, Tum) {
  ScratchDir dir;
  std::vector<StampedPose> poses;
  for (int k = 0; k < 10; ++k) {
    poses.push_back({1403715524922140000 + 25'000'000 * k,
                     {0.515292, 1.996597 + k, 0.971028},
                     Eigen::Quaterniond(0.161869, 0.790012, -0.205215, 0.554587).normalized()});
  }
  ASSERT_TRUE(WriteTum(dir.File("valid.tum"), poses).ok());
  const int accepted = FuzzReader(ReadText(dir.File("valid.tum")), dir.File("t.tum"), kTrials, 24,
                                  [](const std::string& path) {
                                    const StatusOr<std::vector<StampedPose>> read = ReadTum(path);
                                    if (!read.ok()) return read.status();
                                    EXPECT_FALSE(read.value().empty());
                                    for (std::size_t k = 0; k < read.value().size(); ++k) {
                                      EXPECT_NEAR(read.value()[k].q_nb.norm(), 1.0, 1e-14);
                                      EXPECT_GE(read.value()[k].t_ns, 0);
                                      if (k > 0) {
                                        EXPECT_GT(read.value()[k].t_ns, read.value()[k - 1].t_ns);
                                      }
                                    }
                                    return Status::Ok();
                                  });
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, kTrials);
}

TEST(FileFuzz, EurocGroundTruth) {
  ScratchDir dir;
  std::vector<GroundTruthState> states(8);
  for (int k = 0; k < 8; ++k) {
    states[k].t_ns = 1403715524922140000 + 5'000'000 * k;
    states[k].p_n = {0.515292, 1.996597, 0.971028 + k};
    states[k].q_nb = Eigen::Quaterniond(0.161869, 0.790012, -0.205215, 0.554587).normalized();
    states[k].v_n = {-0.006748, -0.01478, -0.00455};
  }
  ASSERT_TRUE(WriteEurocGroundTruth(dir.File("valid.csv"), states).ok());
  const int accepted = FuzzReader(ReadText(dir.File("valid.csv")), dir.File("gt.csv"), kTrials, 25,
                                  [](const std::string& path) {
                                    const StatusOr<std::vector<GroundTruthState>> read =
                                        ReadEurocGroundTruth(path);
                                    if (!read.ok()) return read.status();
                                    for (const GroundTruthState& s : read.value()) {
                                      EXPECT_NEAR(s.q_nb.norm(), 1.0, 1e-14);
                                    }
                                    return Status::Ok();
                                  });
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, kTrials);
}

TEST(FileFuzz, DatasetYaml) {
  ScratchDir dir;
  DatasetConfig config;
  config.imu.rate_hz = 200.0;
  config.imu.accel_noise = 0.0186;
  config.imu.gyro_noise = 1.7e-4;
  config.imu.accel_bias_random_walk = 4.33e-4;
  config.imu.gyro_bias_random_walk = 1.9e-5;
  config.camera.model = CameraModel::kRangeBearingElevation;
  config.camera.range_noise = 5.0;
  config.camera.bearing_noise_rad = 1.7e-3;
  config.camera.elevation_noise_rad = 1.7e-3;
  config.initial.p_n = {0, 0, 100};
  config.prior = PriorSpec{1.0, 1.0, 0.0873};
  config.landmark_prior_var = 1e9;
  config.biases = ImuBiases{{0, 0, 0.1}, {0, 0, 1e-3}};
  const std::string valid = DatasetConfigYaml(config);
  const int accepted =
      FuzzReader(valid, dir.File("dataset.yaml"), kTrials, 26, [](const std::string& path) {
        const StatusOr<DatasetConfig> read = ReadDatasetConfig(path);
        if (!read.ok()) return read.status();
        EXPECT_GT(read.value().imu.rate_hz, 0.0);
        EXPECT_GT(read.value().gravity, 0.0);
        return Status::Ok();
      });
  EXPECT_GT(accepted, 0);  // edits inside comments are harmless
  EXPECT_LT(accepted, kTrials);
}

constexpr int kHardTrials = 150;

bool Plausible(const Eigen::Vector3d& v, const PlausibleRange& range) {
  return range.Contains(v.x()) && range.Contains(v.y()) && range.Contains(v.z());
}

TEST(FileFuzz, AbsurdNumbersAndBinaryBytesNeverPass) {
  ScratchDir dir;
  std::vector<ImuSample> samples;
  for (int k = 0; k < 12; ++k) samples.push_back({1'000'000 * k + 5, {0.01 * k, -0.02, 0.07}, {0.3, 0.1, 9.81}});
  ASSERT_TRUE(WriteImuCsv(dir.File("imu_valid.csv"), samples).ok());
  FuzzReader(ReadText(dir.File("imu_valid.csv")), dir.File("imu.csv"), kHardTrials, 31,
             [](const std::string& path) {
               const StatusOr<std::vector<ImuSample>> imu = ReadImuCsv(path);
               if (!imu.ok()) return imu.status();
               for (const ImuSample& s : imu.value()) {
                 EXPECT_TRUE(Plausible(s.omega_b, plausible::kAngularRate)) << s.omega_b.transpose();
                 EXPECT_TRUE(Plausible(s.f_b, plausible::kSpecificForce)) << s.f_b.transpose();
                 EXPECT_LE(s.t_ns, plausible::kMaxTimestampNs);
               }
               return Status::Ok();
             },
             CorruptHarder);

  std::vector<LandmarkSpec> landmarks;
  for (int i = 0; i < 8; ++i) landmarks.push_back({i, {0.5 * i, 10.0 - i, -1e3 * i}, i % 2 == 0});
  ASSERT_TRUE(WriteLandmarksCsv(dir.File("lm_valid.csv"), landmarks).ok());
  FuzzReader(ReadText(dir.File("lm_valid.csv")), dir.File("lm.csv"), kHardTrials, 32,
             [](const std::string& path) {
               const StatusOr<std::vector<LandmarkSpec>> read = ReadLandmarksCsv(path);
               if (!read.ok()) return read.status();
               for (const LandmarkSpec& lm : read.value()) EXPECT_TRUE(Plausible(lm.m_n, plausible::kPosition));
               return Status::Ok();
             },
             CorruptHarder);

  std::vector<Observation> obs;
  for (int k = 0; k < 6; ++k) obs.push_back({40'000'000 * k, 1, {100.5 + k, 0.25, -1.25}});
  ASSERT_TRUE(WriteObservationsCsv(dir.File("obs_valid.csv"), CameraModel::kRangeBearingElevation, obs).ok());
  FuzzReader(ReadText(dir.File("obs_valid.csv")), dir.File("obs.csv"), kHardTrials, 33,
             [](const std::string& path) {
               const StatusOr<std::vector<Observation>> read =
                   ReadObservationsCsv(path, CameraModel::kRangeBearingElevation);
               if (!read.ok()) return read.status();
               for (const Observation& o : read.value()) EXPECT_TRUE(plausible::kRange.Contains(o.z[0])) << o.z[0];
               return Status::Ok();
             },
             CorruptHarder);

  std::vector<GroundTruthState> states(4);
  for (int k = 0; k < 4; ++k) {
    states[k].t_ns = 1'000'000 * k;
    states[k].p_n = {0.5, 2.0, 1.0 + k};
    states[k].v_n = {-0.1, 0.2, 0.0};
  }
  ASSERT_TRUE(WriteEurocGroundTruth(dir.File("gt_valid.csv"), states).ok());
  FuzzReader(ReadText(dir.File("gt_valid.csv")), dir.File("gt.csv"), kHardTrials, 34,
             [](const std::string& path) {
               std::vector<std::string> warnings;
               const StatusOr<std::vector<GroundTruthState>> read = ReadEurocGroundTruth(path, &warnings);
               for (const std::string& w : warnings) EXPECT_EQ(EscapeForMessage(w), w);
               if (!read.ok()) return read.status();
               for (const GroundTruthState& g : read.value()) {
                 EXPECT_TRUE(Plausible(g.p_n, plausible::kPosition));
                 EXPECT_TRUE(Plausible(g.v_n, plausible::kVelocity));
                 EXPECT_TRUE(Plausible(g.biases.gyro, plausible::kGyroBias));
               }
               return Status::Ok();
             },
             CorruptHarder);

  const std::string scenario = ReadText(testing::SourcePath("scenarios/paper-section-6.yaml"));
  FuzzReader(scenario, dir.File("s.yaml"), kHardTrials, 35,
             [](const std::string& path) {
               const StatusOr<Scenario> s = LoadScenarioFile(path);
               if (!s.ok()) return s.status();
               EXPECT_TRUE(plausible::kImuRate.Contains(s.value().imu.rate_hz));
               EXPECT_TRUE(plausible::kGravity.Contains(s.value().gravity));
               for (const LandmarkSpec& lm : s.value().landmarks) EXPECT_TRUE(Plausible(lm.m_n, plausible::kPosition));
               return Status::Ok();
             },
             CorruptHarder);
}

TEST(FileFuzz, ACorruptedOutputMarkerNeverDeletesAUsersFile) {
  ScratchDir dir;
  const std::string out = dir.File("out");
  const auto write = [](const std::string& staging) {
    Status s = WriteFileAtomically(staging + "/a.txt", "a");
    if (s.ok()) s = EnsureDirectory(staging + "/sub");
    if (s.ok()) s = WriteFileAtomically(staging + "/sub/b.txt", "b");
    return s;
  };
  OutputFolderOptions options;
  options.command = "refine";
  std::mt19937 rng(36);
  for (int trial = 0; trial < 150; ++trial) {
    std::filesystem::remove_all(out);
    ASSERT_TRUE(WriteOutputFolder(out, options, write).ok());
    WriteText(out + "/keep.txt", "mine");
    WriteText(out + "/sub/keep.txt", "mine too");
    const std::string marker = out + "/" + kOutputMarkerFile;
    WriteText(marker, CorruptHarder(ReadText(marker), &rng));
    options.overwrite = trial % 2 == 0;
    const Status s = WriteOutputFolder(out, options, write);
    if (!s.ok()) {
      EXPECT_EQ(s.message().rfind(out + ": ", 0), 0u) << s.message();
      EXPECT_EQ(EscapeForMessage(s.message()), s.message());
    }
    EXPECT_EQ(ReadText(out + "/keep.txt"), "mine") << trial;
    EXPECT_EQ(ReadText(out + "/sub/keep.txt"), "mine too") << trial;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) EXPECT_EQ(e.path().filename(), "out");
  }
}

}  // namespace
}  // namespace obslam
