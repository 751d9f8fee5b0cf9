# A 30 s flight over three surveyed landmarks, observed at 1 Hz as relative
# positions (0.1 m), from an initial estimate drawn from a 15 deg per-axis
# attitude prior (errors up to ~30 deg occur) and 1/sqrt(3) m per axis of
# position: the case that starved the EKF's per-observation NIS gate
# (README: "The EKF's update and gate").
name: large-attitude-error
gravity: 9.81
initial: {position: [0, 0, 50], velocity: [5, 0, 0], attitude_rpy_deg: [0, 0, 0]}
trajectory:
  kind: segments
  segments:
    - {duration: 15, specific_force: [0, 0.2, 9.81]}
    - {duration: 15, specific_force: [0.2, 0, 9.81]}
landmarks:
  - {id: 1, position: [20, 10, 0], known: true}
  - {id: 2, position: [80, -10, 0], known: true}
  - {id: 3, position: [140, 20, 0], known: true}
visibility: [[1, 2, 3], [1, 2, 3]]
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.05}
camera: {model: relative_position, rate_hz: 1, position_noise: 0.1}
prior: {position_var: 0.3333, velocity_var: 0.01, attitude_var: 0.0685}
