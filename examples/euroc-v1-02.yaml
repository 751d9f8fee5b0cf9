# Real IMU, simulated landmarks: the EuRoC MAV flight V1_02_medium (40 s excerpt in
# ../shared/data) as a scenario. The ground truth (Vicon + EuRoC's estimate, 40 Hz) becomes a
# C2 spline; the dataset's imu.csv is the real ADIS16448 log over the window the ground truth
# covers, with its real biases and noise; landmark observations are simulated along the ground
# truth. Paths are relative to this file.
#
#   build/obslam simulate --scenario examples/euroc-v1-02.yaml --out euroc-v1-02
name: euroc-v1-02-simulated-landmarks
trajectory:
  kind: euroc
  groundtruth: ../../shared/data/euroc/V1_02_medium_40s/gt0_data.csv
  imu: ../../shared/data/euroc/V1_02_medium_40s/imu0_data.csv
# The Vicon room: landmarks scattered on and around its walls.
landmarks: {random: {count: 150, min: [-6, -6, 0], max: [6, 7, 4], seed: 1}}
# The estimator's noise model: EuRoC's published densities (imu0_sensor.yaml) per sample at
# 200 Hz: gyro 1.6968e-4 rad/s/sqrt(Hz) * sqrt(200) = 0.1375 deg/s, accel 2.0e-3 * sqrt(200)
# = 0.0283 m/s^2; random walks 1.9393e-5 rad/s/sqrt(s) = 0.00111 deg/s/sqrt(s) and
# 3.0e-3 m/s^2/sqrt(s).
imu: {rate_hz: 200, accel_noise: 0.0283, gyro_noise_deg_s: 0.1375,
      accel_bias_random_walk: 0.003, gyro_bias_random_walk_deg_s: 0.00111}
# cam0 looks along the IMU's +z axis.
camera: {model: relative_position, rate_hz: 20, fov_half_angle_deg: 60, mount_axis: [0, 0, 1],
         position_noise: 0.02}
prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}
