# The covariance simulation of Section 6 of "A Unified Approach of Observability Analysis for
# Airborne SLAM" (Tables 2 and 3), mapped from the paper's (N, E, U) vectors to ENU
# (x = E, y = N, z = U): P0 = (0, 0, 100), V0 = (0, 0.1, 0), segment 2 specific force
# (0.1, 0, g), F1 = (0, 10, 0), F2 = (100, 20, 0).
# The paper's +-15 deg field of view cannot produce its case-2 visibility for a downward
# camera (feature 2 is about 45 deg off nadir at t = 50 s), so the explicit case-2 schedule
# is used; the field of view is kept for reference.
name: paper-section-6
gravity: 9.81
initial: {position: [0, 0, 100], velocity: [0, 0.1, 0], attitude_rpy_deg: [0, 0, 0]}
trajectory:
  kind: segments
  segments:
    - {duration: 50, specific_force: [0, 0, 9.81]}
    - {duration: 50, specific_force: [0.1, 0, 9.81]}
landmarks:
  - {id: 1, position: [0, 10, 0]}
  - {id: 2, position: [100, 20, 0]}
visibility: [[1], [1, 2]]
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}
camera: {model: range_bearing_elevation, rate_hz: 25, fov_half_angle_deg: 15,
         range_noise: 5, bearing_noise_deg: 0.1, elevation_noise_deg: 0.1}
prior: {position_var: 1, velocity_var: 1, attitude_var: 0.0873}
landmark_prior_var: 1.0e9
