# Real IMU, real stereo calibration, simulated pixel tracks: the EuRoC MAV flight
# V1_02_medium (40 s excerpt in ../shared/data) as a scenario, seen by the VI-Sensor's
# two cameras (EuRoC's cam0/cam1 sensor.yaml: MT9M034, 752 x 480, radial-tangential
# distortion, 11 cm baseline) through their real intrinsics and camera-to-IMU extrinsics.
# The ground truth becomes a C2 spline; imu.csv is the real ADIS16448 log with its real
# biases. A frontend-like tracker follows about 100 landmarks per frame for 1 to 3 s each
# (scenario.h, PixelTrackSpec), 1 px noise. Paths are relative to this file.
#
#   build/obslam simulate --scenario examples/euroc-v1-02-stereo.yaml --out euroc-stereo
name: euroc-v1-02-stereo-pixel-tracks
trajectory:
  kind: euroc
  groundtruth: ../../shared/data/euroc/V1_02_medium_40s/gt0_data.csv
  imu: ../../shared/data/euroc/V1_02_medium_40s/imu0_data.csv
# The Vicon room (about 8 x 8 x 4 m around the flight): enough points that tracks of
# 1-3 s never run out of fresh landmarks.
landmarks: {random: {count: 6000, min: [-6, -6, -0.5], max: [6, 7, 4.5], seed: 1}}
# EuRoC's published densities (imu0_sensor.yaml) per sample at 200 Hz (see euroc-v1-02.yaml).
imu: {rate_hz: 200, accel_noise: 0.0283, gyro_noise_deg_s: 0.1375,
      accel_bias_random_walk: 0.003, gyro_bias_random_walk_deg_s: 0.00111}
camera:
  model: pinhole
  rate_hz: 20
  pixel_noise: 1.0
  cameras:
    - {sensor_yaml: ../../shared/data/euroc/cam0_sensor.yaml}
    - {sensor_yaml: ../../shared/data/euroc/cam1_sensor.yaml}
  tracks: {per_frame: 100, length_s: [1, 3], outlier_fraction: 0, range: [0.3, 15]}
prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}
