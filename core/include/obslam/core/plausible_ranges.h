#ifndef OBSLAM_CORE_PLAUSIBLE_RANGES_H_
#define OBSLAM_CORE_PLAUSIBLE_RANGES_H_

// Plausible ranges of the physical inputs, checked wherever a value is read
// (scenario files, dataset.yaml, the CSV files of a dataset). A value outside
// its range is a unit mistake or garbage; accepted, it would make every later
// number meaningless without any error (an IMU reading of 1e308 integrates to
// a trajectory near 1e306 with all standard deviations 0), so the readers
// refuse it, naming file, line and field:
//   "imu.csv:12: column 2 (w_RS_S_x [rad s^-1]): 1e+308 is outside the
//    plausible range [-100, 100] rad/s of an angular rate"
// Each range is in the unit the file gives the value in; the bounds are
// generous (a navigation-grade or consumer IMU, an aircraft or a drone in a
// local-level frame) and are documented in README.md ("Plausible ranges").

#include <cstdint>
#include <string>

namespace obslam {

struct PlausibleRange {
  double min;
  double max;
  const char* unit;  // of the value as the file gives it
  const char* what;  // "an angular rate"

  bool Contains(double v) const { return v >= min && v <= max; }
  // "1e+308 is outside the plausible range [-100, 100] rad/s of an angular rate".
  std::string Outside(double value) const;
};

namespace plausible {

// A local-level frame spans at most 10,000 km (positions, landmarks, position
// fixes, body-frame relative positions, ranges).
inline constexpr PlausibleRange kPosition{-1e7, 1e7, "m", "a position"};
inline constexpr PlausibleRange kRange{0.0, 1e7, "m", "a range"};
inline constexpr PlausibleRange kVelocity{-1e4, 1e4, "m/s", "a velocity"};
// IMU readings (imu.csv) and what produces them (scenario specific forces).
inline constexpr PlausibleRange kAngularRate{-100.0, 100.0, "rad/s", "an angular rate"};
inline constexpr PlausibleRange kSpecificForce{-1e3, 1e3, "m/s^2", "a specific force"};
inline constexpr PlausibleRange kAccelBias{-100.0, 100.0, "m/s^2", "an accelerometer bias"};
inline constexpr PlausibleRange kGyroBias{-10.0, 10.0, "rad/s", "a gyro bias"};
inline constexpr PlausibleRange kGyroBiasDeg{-500.0, 500.0, "deg/s", "a gyro bias"};
inline constexpr PlausibleRange kGravity{0.1, 100.0, "m/s^2", "gravity"};
inline constexpr PlausibleRange kAttitudeDeg{-360.0, 360.0, "deg", "an attitude angle"};
inline constexpr PlausibleRange kMountAxis{-1e6, 1e6, "", "a direction's component"};
// Sensor rates.
inline constexpr PlausibleRange kImuRate{1.0, 1e4, "Hz", "an IMU rate"};
inline constexpr PlausibleRange kCameraRate{1e-3, 1e4, "Hz", "a camera rate"};
inline constexpr PlausibleRange kGpsRate{1e-3, 1e3, "Hz", "a position-fix rate"};
// Noise, per sample (1 sigma); 0 is exact simulated data.
inline constexpr PlausibleRange kAccelNoise{0.0, 100.0, "m/s^2", "accelerometer noise"};
inline constexpr PlausibleRange kGyroNoiseDeg{0.0, 100.0, "deg/s", "gyro noise"};
inline constexpr PlausibleRange kAccelRandomWalk{0.0, 10.0, "m/s^2/sqrt(s)", "an accelerometer bias random walk"};
inline constexpr PlausibleRange kGyroRandomWalkDeg{0.0, 100.0, "deg/s/sqrt(s)", "a gyro bias random walk"};
inline constexpr PlausibleRange kDistanceNoise{0.0, 1e4, "m", "a position or range noise"};
inline constexpr PlausibleRange kAngleNoiseDeg{0.0, 180.0, "deg", "an angle noise"};
inline constexpr PlausibleRange kPixelNoise{0.0, 1e3, "px", "a pixel noise"};
// Simulated feature tracks (scenario.h, PixelTrackSpec).
inline constexpr PlausibleRange kTrackLength{1e-3, 1e6, "s", "a track length"};
inline constexpr PlausibleRange kOutlierFraction{0.0, 0.5, "", "an outlier fraction"};
inline constexpr PlausibleRange kViewRange{0.0, 1e9, "m", "a viewing range"};
inline constexpr int kMaxTracksPerFrame = 100'000;
inline constexpr PlausibleRange kPositionSigma{1e-6, 1e6, "m", "a position-fix sigma"};
// Prior variances of the initial state and the landmarks.
inline constexpr PlausibleRange kPositionVar{1e-12, 1e14, "m^2", "a position variance"};
inline constexpr PlausibleRange kVelocityVar{1e-12, 1e8, "(m/s)^2", "a velocity variance"};
inline constexpr PlausibleRange kAttitudeVar{1e-12, 10.0, "rad^2", "an attitude variance"};
inline constexpr PlausibleRange kAccelBiasVar{1e-16, 1e4, "(m/s^2)^2", "an accelerometer bias variance"};
inline constexpr PlausibleRange kGyroBiasVar{1e-20, 10.0, "(rad/s)^2", "a gyro bias variance"};
inline constexpr PlausibleRange kLandmarkPriorVar{1e-12, 1e14, "m^2", "a landmark prior variance"};
// Times: offsets into a pose file [s].
inline constexpr PlausibleRange kTimeOffset{0.0, 1e6, "s", "a time offset"};

// The estimators weight measurements by 1 / noise: for them a noise value
// must be at least this (in its file's unit), not 0.
inline constexpr double kMinEstimationNoise = 1e-9;

// Timestamps [ns]: not negative, at most 2^62 (the year 2116 in Unix time),
// which leaves room for time arithmetic in int64.
inline constexpr std::int64_t kMaxTimestampNs = std::int64_t{1} << 62;

}  // namespace plausible
}  // namespace obslam

#endif  // OBSLAM_CORE_PLAUSIBLE_RANGES_H_
