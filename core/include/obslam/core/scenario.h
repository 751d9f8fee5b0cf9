#ifndef OBSLAM_CORE_SCENARIO_H_
#define OBSLAM_CORE_SCENARIO_H_

// A scenario: the true flight, the map, the sensors and the prior, as read
// from a scenario YAML file (keys documented in scenario_loader.h).
//
// Units: metres, seconds, radians inside the program. Noise values are
// per-sample standard deviations (1 sigma) at the sensor's rate; the YAML file
// gives angles in degrees where the key says so (`_deg`, `_deg_s`).

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "obslam/core/camera_model.h"
#include "obslam/core/imu_sample.h"
#include "obslam/core/nav_state.h"
#include "obslam/core/pinhole_camera.h"
#include "obslam/core/position_fix.h"
#include "obslam/core/segments_trajectory.h"
#include "obslam/core/status.h"
#include "obslam/core/trajectory.h"

namespace obslam {

struct LandmarkSpec {
  int id = 0;
  Eigen::Vector3d m_n = Eigen::Vector3d::Zero();  // [m]
  bool known = false;  // surveyed: estimators hold it fixed.
};

// IMU noise model. White noise is given per sample (1 sigma at rate_hz); a
// noise density sigma_d [unit/sqrt(Hz)] corresponds to sigma_d * sqrt(rate_hz)
// per sample (PerSampleSigma). Bias random walk: over dt the bias changes by
// a Gaussian of sigma = random_walk * sqrt(dt).
struct ImuSpec {
  double rate_hz = 100.0;
  double accel_noise = 0.0;             // [m/s^2] per sample, 1 sigma.
  double gyro_noise = 0.0;              // [rad/s] per sample, 1 sigma.
  double accel_bias_random_walk = 0.0;  // [m/s^2/sqrt(s)] = [m/s^3/sqrt(Hz)]
  double gyro_bias_random_walk = 0.0;   // [rad/s/sqrt(s)] = [rad/s^2/sqrt(Hz)]
  ImuBiases bias;  // simulation only: the true initial biases.
};

// The one conversion from a white-noise density [unit/sqrt(Hz)] to the
// per-sample standard deviation at rate_hz.
inline double PerSampleSigma(double density, double rate_hz) { return density * std::sqrt(rate_hz); }

// How `obslam simulate` tracks landmarks in pinhole images, the way a
// feature frontend does: at each camera epoch every live track that is still
// in view continues until it reaches its length, drawn uniformly from
// [min_length_s, max_length_s]; then new tracks start on landmarks in view
// that no track has followed yet, in random order, until per_frame tracks are
// live. A landmark is in view of a camera when it is min_range to max_range
// in front of it and projects inside its image; a pixel that noise pushes out
// of the image is not reported. A track id is the landmark's id. An outlier
// track (outlier_fraction of the tracks started) reports every pixel moved by
// one constant offset, uniform in direction and 10 to 50 px long, per camera:
// no static point explains it.
struct PixelTrackSpec {
  int per_frame = 100;
  double min_length_s = 1.0;
  double max_length_s = 3.0;
  double outlier_fraction = 0.0;
  double min_range = 0.1;   // [m], along the optical axis
  double max_range = 1e9;   // [m], along the optical axis
};

struct CameraSpec {
  CameraModel model = CameraModel::kRelativePosition;
  double rate_hz = 25.0;
  // Field of view: a cone of this half-angle about mount_axis_b. Absent only
  // when the scenario gives an explicit visibility schedule.
  std::optional<double> fov_half_angle_rad;
  Eigen::Vector3d mount_axis_b{0.0, 0.0, -1.0};  // unit; default straight down.
  double range_noise = 0.0;          // [m]
  double bearing_noise_rad = 0.0;    // [rad]
  double elevation_noise_rad = 0.0;  // [rad]
  double position_noise = 0.0;       // [m], relative_position only.
  // pinhole only: the calibrated cameras (one: monocular, two: stereo; the
  // index is tracks.csv's camera column), the pixel noise [px] per axis, 1
  // sigma, and how a simulation tracks landmarks.
  std::vector<PinholeCamera> pinhole_cameras;
  double pixel_noise = 0.0;
  PixelTrackSpec tracks;
};

// Variances of the initial state estimate.
struct PriorSpec {
  double position_var = 1.0;  // [m^2]
  double velocity_var = 1.0;  // [(m/s)^2]
  double attitude_var = 0.0;  // [rad^2]
};

// Prior variances of the initial bias estimate, per axis, for the estimators
// that estimate biases. The defaults bound a consumer MEMS IMU's turn-on
// bias (0.5 m/s^2 and 0.05 rad/s = 2.9 deg/s, 1 sigma); a tactical-grade
// IMU's datasheet gives smaller ones.
struct BiasPriorSpec {
  double accel_var = 0.25;   // [(m/s^2)^2]
  double gyro_var = 0.0025;  // [(rad/s)^2]
};

struct TrajectorySpec {
  enum class Kind {
    kSegments,  // piecewise-constant specific force from `initial`
    kTum,       // a TUM pose file through a C2 spline
    kEuroc,     // EuRoC ground truth through a C2 spline, optionally with the real IMU log
  };
  Kind kind = Kind::kSegments;
  std::vector<SpecificForceSegment> segments;  // kSegments
  std::string pose_file;  // kTum: TUM file; kEuroc: state_groundtruth_estimate0 csv
  std::string imu_file;   // kEuroc, optional: the real IMU log (EuRoC ASL) to use
  // Optional window of the pose file: from start_s after its first pose, for
  // duration_s (0: to the end).
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct Scenario {
  std::string name;
  std::string source;  // file path or built-in name, for messages.
  std::string directory;  // of the scenario file; relative paths in it resolve here.
  double gravity = 9.81;  // [m/s^2]
  NavState initial;       // true initial state (segments trajectories; otherwise from the pose file).
  TrajectorySpec trajectory;
  std::vector<LandmarkSpec> landmarks;
  // Landmark ids seen in each segment; absent: the camera's field of view.
  std::optional<std::vector<std::vector<int>>> visibility;
  ImuSpec imu;
  CameraSpec camera;
  std::optional<PriorSpec> prior;             // absent: free gauge.
  std::optional<double> landmark_prior_var;   // [m^2]
  std::optional<BiasPriorSpec> bias_prior;    // absent: BiasPriorSpec's defaults
  std::optional<PositionFixSpec> gps;         // absent: no position fixes.

  Eigen::Vector3d gravity_n() const { return GravityNav(gravity); }
  // Index into landmarks of the landmark with this id, or -1.
  int LandmarkIndex(int id) const;
};

// The true trajectory the scenario describes (reading its pose file, if any).
StatusOr<std::unique_ptr<Trajectory>> MakeTrajectory(const Scenario& scenario);

}  // namespace obslam

#endif  // OBSLAM_CORE_SCENARIO_H_
