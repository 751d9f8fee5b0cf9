# The EuRoC MAV flight V1_02_medium (40 s excerpt in ../shared/data) with a simulated IMU:
# the ground truth (Vicon + EuRoC's estimate, 40 Hz) becomes a C2 spline, and the IMU and the
# landmark observations are simulated along it, with the noise of examples/euroc-v1-02.yaml and
# biases that start at the real log's (EuRoC's estimate at the start of the excerpt) and walk
# at the published random-walk densities. The Monte Carlo of the bias-estimating filters:
#
#   build/obslam bench --parts monte_carlo --scenario examples/euroc-v1-02-simulated-imu.yaml
name: euroc-v1-02-simulated-imu
trajectory:
  kind: euroc
  groundtruth: ../../shared/data/euroc/V1_02_medium_40s/gt0_data.csv
  duration_s: 40  # the window of the real IMU log of examples/euroc-v1-02.yaml
landmarks: {random: {count: 150, min: [-6, -6, 0], max: [6, 7, 4], seed: 1}}
imu: {rate_hz: 200, accel_noise: 0.0283, gyro_noise_deg_s: 0.1375,
      accel_bias_random_walk: 0.003, gyro_bias_random_walk_deg_s: 0.00111,
      accel_bias: [-0.014, 0.105, 0.093], gyro_bias_deg_s: [-0.124, 1.19, 4.34]}
camera: {model: relative_position, rate_hz: 20, fov_half_angle_deg: 60, mount_axis: [0, 0, 1],
         position_noise: 0.02}
prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}
