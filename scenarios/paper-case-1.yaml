# Table 1, case 1, of "A Unified Approach of Observability Analysis for Airborne SLAM":
# feature 1 in segment 1, feature 2 in segment 2.
# The trajectory and map are those of the paper's Section 6, mapped from its (N, E, U)
# vectors to ENU (x = E, y = N, z = U); the paper's relative-position sensor (eq. 2).
name: paper-case-1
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
visibility: [[1], [2]]
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.1}
camera: {model: relative_position, rate_hz: 25, fov_half_angle_deg: 15, position_noise: 0.1}
prior: {position_var: 1, velocity_var: 1, attitude_var: 0.0873}
landmark_prior_var: 1.0e9
