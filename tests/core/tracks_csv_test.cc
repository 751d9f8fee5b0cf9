#include "obslam/core/tracks_csv.h"

#include <random>

#include <gtest/gtest.h>

#include "io_test_utils.h"

namespace obslam {
namespace {

using testing::BadInput;
using testing::ReadText;
using testing::ScratchDir;
using testing::WriteText;

constexpr char kHeader[] = "#timestamp [ns],camera,track_id,u [px],v [px]\n";

// A stereo pair of 752 x 480 and 640 x 400 images (sizes differ so that the
// bounds are checked per camera).
std::vector<PinholeCamera> StereoPair() {
  std::vector<PinholeCamera> cameras;
  for (const auto& [w, h] : {std::pair{752, 480}, std::pair{640, 400}}) {
    cameras.push_back(PinholeCamera::Create({450.0, 450.0, w / 2.0, h / 2.0}, LensDistortion(), w, h,
                                            Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero())
                          .value());
  }
  return cameras;
}

TEST(TracksCsv, RoundTripIsExactAndTextIsAFixedPoint) {
  ScratchDir dir;
  const std::vector<PinholeCamera> cameras = StereoPair();
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.5, 639.4999);
  std::uniform_real_distribution<double> v(-0.5, 399.4999);
  std::vector<PixelObservation> observations;
  TimeNs t = 1403715523912143104;
  for (int frame = 0; frame < 100; ++frame, t += 50'000'000) {
    for (int track = frame; track < frame + 20; ++track) {
      for (int camera = 0; camera < 2; ++camera) {
        if ((rng() % 3) == 0) continue;
        observations.push_back({t, camera, track, {u(rng), v(rng)}});
      }
    }
  }
  ASSERT_TRUE(WriteTracksCsv(dir.File("tracks.csv"), observations).ok());
  const StatusOr<std::vector<PixelObservation>> read = ReadTracksCsv(dir.File("tracks.csv"), cameras);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read.value().size(), observations.size());
  for (std::size_t k = 0; k < observations.size(); ++k) {
    EXPECT_EQ(read.value()[k].t_ns, observations[k].t_ns);
    EXPECT_EQ(read.value()[k].camera, observations[k].camera);
    EXPECT_EQ(read.value()[k].track_id, observations[k].track_id);
    EXPECT_EQ(read.value()[k].uv, observations[k].uv) << "row " << k;
  }
  ASSERT_TRUE(WriteTracksCsv(dir.File("again.csv"), read.value()).ok());
  EXPECT_EQ(ReadText(dir.File("again.csv")), ReadText(dir.File("tracks.csv")));
  EXPECT_EQ(ReadText(dir.File("tracks.csv")).rfind(kHeader, 0), 0u);
}

TEST(TracksCsv, AcceptsFrontendSpacingAndAnEmptyFile) {
  ScratchDir dir;
  WriteText(dir.File("tracks.csv"),
            "#timestamp [ns], camera, track_id, u [px], v [px]\r\n10, 0, 3, 12.5, -0.5\r\n\r\n");
  const StatusOr<std::vector<PixelObservation>> read = ReadTracksCsv(dir.File("tracks.csv"), StereoPair());
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read.value().size(), 1u);
  EXPECT_EQ(read.value()[0].uv, Eigen::Vector2d(12.5, -0.5));
  WriteText(dir.File("tracks.csv"), kHeader);
  EXPECT_TRUE(ReadTracksCsv(dir.File("tracks.csv"), StereoPair()).value().empty());
}

TEST(TracksCsv, BadRowsNameTheLineAndColumn) {
  ScratchDir dir;
  const std::string h = kHeader;
  const std::string ok = "100,0,1,10.0,20.0\n";
  const std::vector<BadInput> cases = {
      {"", ": ", "empty"},
      {"#timestamp [ns],landmark_id,x [m],y [m],z [m]\n", ":1:", "header"},
      {h + ok + "99,0,2,10.0,20.0\n", ":3:", "column 1 (timestamp [ns]): is before the timestamp on line 2"},
      {h + "100,2,1,10.0,20.0\n", ":2:", "column 2 (camera): camera 2 is not one of the 2 cameras"},
      {h + "100,-1,1,10.0,20.0\n", ":2:", "column 2 (camera)"},
      {h + "100,0,-4,10.0,20.0\n", ":2:", "column 3 (track_id): track ids must not be negative"},
      {h + ok + "100,1,1,10.0,20.0\n" + ok, ":4:", "track 1 is already seen by this camera at this time on line 2"},
      {h + "100,0,1,751.5,20.0\n", ":2:", "column 4 (u [px]): '751.5' is outside the image of camera 0 (752 x 480 px)"},
      {h + "100,1,1,700.0,20.0\n", ":2:", "outside the image of camera 1 (640 x 400 px)"},
      {h + "100,0,1,10.0,-0.6\n", ":2:", "column 5 (v [px])"},
      {h + "100,0,1,nan,20.0\n", ":2:", "column 4 (u [px])"},
      {h + "100,0,1,10.0\n", ":2:", "expected 5 columns"},
      {h + "100,0,x,10.0,20.0\n", ":2:", "column 3 (track_id)"},
  };
  testing::ExpectRejected(cases, dir.File("tracks.csv"), [](const std::string& p) {
    return ReadTracksCsv(p, StereoPair()).status();
  });
}

TEST(TracksCsv, CorruptedFilesNeverCrash) {
  ScratchDir dir;
  std::string valid = kHeader;
  for (int k = 0; k < 30; ++k) {
    valid += std::to_string(1000 + 50 * (k / 3)) + "," + std::to_string(k % 2) + "," +
             std::to_string(k) + ",123.25,45.5\n";
  }
  const int accepted =
      testing::FuzzReader(valid, dir.File("tracks.csv"), 400, 23, [](const std::string& p) {
        const StatusOr<std::vector<PixelObservation>> read = ReadTracksCsv(p, StereoPair());
        if (read.ok()) {
          for (const PixelObservation& o : read.value()) EXPECT_TRUE(o.camera == 0 || o.camera == 1);
        }
        return read.status();
      });
  EXPECT_LT(accepted, 400);
}

}  // namespace
}  // namespace obslam
