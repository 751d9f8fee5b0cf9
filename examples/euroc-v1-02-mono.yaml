# Real IMU, real calibration of EuRoC's cam0, simulated pixel tracks: the monocular
# counterpart of euroc-v1-02-stereo.yaml (same flight, landmarks, tracker and noise; only
# the left camera). Paths are relative to this file.
#
#   build/obslam simulate --scenario examples/euroc-v1-02-mono.yaml --out euroc-mono
name: euroc-v1-02-mono-pixel-tracks
trajectory:
  kind: euroc
  groundtruth: ../../shared/data/euroc/V1_02_medium_40s/gt0_data.csv
  imu: ../../shared/data/euroc/V1_02_medium_40s/imu0_data.csv
landmarks: {random: {count: 6000, min: [-6, -6, -0.5], max: [6, 7, 4.5], seed: 1}}
imu: {rate_hz: 200, accel_noise: 0.0283, gyro_noise_deg_s: 0.1375,
      accel_bias_random_walk: 0.003, gyro_bias_random_walk_deg_s: 0.00111}
camera:
  model: pinhole
  rate_hz: 20
  pixel_noise: 1.0
  cameras:
    - {sensor_yaml: ../../shared/data/euroc/cam0_sensor.yaml}
  tracks: {per_frame: 100, length_s: [1, 3], outlier_fraction: 0, range: [0.3, 15]}
prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}
