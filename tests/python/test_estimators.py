"""The smoother and the EKFs from Python: arrays that are the estimate the
summary describes (RMSE recomputed from them), covariances that are
covariances, and option errors."""
import numpy as np
import pytest

import obslam


def position_rmse(result, truth):
    """RMSE of result's positions against the truth at the same times [m]."""
    index = np.searchsorted(truth["t"], result["t"])
    assert np.allclose(truth["t"][index], result["t"], atol=1e-9)
    error = result["position"] - truth["position"][index]
    return float(np.sqrt(np.mean(np.sum(error ** 2, axis=1))))


def check_covariances(cov, n):
    assert cov.shape == (n, 9, 9)
    np.testing.assert_allclose(cov, np.transpose(cov, (0, 2, 1)), atol=1e-12 * np.abs(cov).max())
    assert np.all(np.linalg.eigvalsh(cov).min(axis=1) > -1e-9 * np.abs(cov).max())


def test_refine_returns_the_estimate_its_summary_evaluates(paper):
    r = obslam.refine(paper)
    summary = r["summary"]
    assert summary["estimator"] == "batch" and summary["converged"]
    n = summary["keyframes"]
    assert r["position"].shape == (n, 3) and r["velocity"].shape == (n, 3) and r["attitude"].shape == (n, 4)
    check_covariances(r["covariance"], n)
    assert r["landmarks"]["position"].shape == (summary["landmarks"], 3)
    assert abs(position_rmse(r, paper.truth) - summary["rmse"]["position_m"]) < 1e-6


def test_refine_reports_the_variance_factor_of_each_sensors_noise(paper):
    stated = obslam.refine(paper, covariance=False, noise_model="stated")["summary"]
    assert stated["noise_model"] == "stated"
    for group in ("imu", "camera"):
        fit = stated["noise"][group]
        assert 0 < fit["redundancy"] < fit["residuals"]
        assert abs(fit["chi_square"] / fit["redundancy"] - fit["variance_factor"]) < 1e-9 * fit["variance_factor"]
    with pytest.raises(ValueError, match="noise_model"):
        obslam.refine(paper, noise_model="guessed")


def test_ekf_weighted_by_refines_noise_scales(paper):
    scales = {"imu": 2.0, "camera": 1.5}
    stated = obslam.ekf(paper, variant="invariant")["summary"]
    weighted = obslam.ekf(paper, variant="invariant", noise_scales=scales)["summary"]
    # Larger sigmas: the same innovations over a larger covariance.
    assert weighted["mean_nis"] < stated["mean_nis"]
    with pytest.raises(ValueError, match="not a noise group"):
        obslam.ekf(paper, noise_scales={"lidar": 2.0})
    with pytest.raises(ValueError, match="positive finite"):
        obslam.ekf(paper, noise_scales={"imu": -1.0})


def test_every_ekf_variant_runs_and_says_whether_it_was_lost(paper):
    for variant in ("standard", "fej", "invariant"):
        r = obslam.ekf(paper, variant=variant)
        assert r["lost"] is False, variant
        assert r["summary"]["estimator"].endswith("ekf"), r["summary"]["estimator"]
        check_covariances(r["covariance"], r["t"].size)
        assert abs(position_rmse(r, paper.truth) - r["summary"]["rmse"]["position_m"]) < 1e-6, variant


def test_bad_option_values_are_value_errors(paper):
    with pytest.raises(ValueError, match="gauge must be prior, fixed or free, got 'loose'"):
        obslam.refine(paper, gauge="loose")
    with pytest.raises(ValueError, match="variant must be standard, fej, invariant or truth"):
        obslam.ekf(paper, variant="ukf")
    with pytest.raises(ValueError, match="robust_loss must be none, huber or cauchy, got 'tukey'"):
        obslam.refine(paper, robust_loss="tukey")
    with pytest.raises(ValueError, match="max_iterations must be positive"):
        obslam.refine(paper, max_iterations=0)


SWERVE_STEREO = """name: swerve-stereo
initial: {position: [0, 0, 2], velocity: [1.5, 0, 0]}
trajectory: {kind: segments, segments: [{duration: 4, specific_force: [0, 0.4, 9.81]},
  {duration: 4, specific_force: [0.3, -0.4, 10.1]}]}
landmarks: {random: {count: 2000, min: [-2, -15, -4], max: [30, 15, 8], seed: 2}}
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.05}
prior: {position_var: 1.0e-4, velocity_var: 1.0e-4, attitude_var: 1.0e-4}
camera:
  model: pinhole
  rate_hz: 10
  pixel_noise: 1
  cameras:
    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, 0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],
       intrinsics: [400, 400, 319.5, 239.5], distortion_model: none}
    - {T_BS: [0, 0, 1, 0.1, -1, 0, 0, -0.05, 0, -1, 0, 0, 0, 0, 0, 1], resolution: [640, 480],
       intrinsics: [400, 400, 319.5, 239.5], distortion_model: none}
  tracks: {per_frame: 30, length_s: [1, 3], range: [0.5, 30]}
"""


def test_refine_with_keyframes_apart_from_the_frames(tmp_path):
    scenario = tmp_path / "swerve.yaml"
    scenario.write_text(SWERVE_STEREO)
    d = obslam.simulate(str(scenario), seed=4, exact_initial=True)
    every = obslam.refine(d, covariance=False)
    spaced = obslam.refine(d, covariance=False, keyframe_interval=0.35)
    assert spaced["summary"]["converged"]
    # A keyframe every 4th frame, at the frame times, every pixel in the problem.
    assert 3 * spaced["summary"]["keyframes"] < every["summary"]["keyframes"]
    assert abs(spaced["summary"]["observations"] - every["summary"]["observations"]) < 0.02 * every["summary"]["observations"]
    assert np.all(np.isin(spaced["t"], every["t"]))
    assert position_rmse(spaced, d.truth) < 1.2 * position_rmse(every, d.truth)
    # What the IMU noise over the interval adds to the frames' pixels: reported,
    # small here (no warning), and absent without frames.
    noise = spaced["summary"]["frame_pose_noise"]
    assert noise["observations"] > 0
    assert 0 < noise["median_share"] <= noise["largest_share"]
    assert noise["median_share"] < 0.1
    assert "frame_pose_noise" not in every["summary"]
    with pytest.raises(ValueError, match="keyframe_interval"):
        obslam.refine(d, keyframe_interval=-1.0)


NO_PRIOR = """name: no-prior
initial: {position: [0, 0, 2], velocity: [1, 0, 0]}
trajectory: {kind: segments, segments: [{duration: 4, specific_force: [0, 0.2, 9.81]}]}
landmarks: {random: {count: 20, min: [-5, -5, -2], max: [10, 5, 4], seed: 1}}
imu: {rate_hz: 100, accel_noise: 0.01, gyro_noise_deg_s: 0.05}
camera: {model: relative_position, rate_hz: 10, fov_half_angle_deg: 60, mount_axis: [1, 0, 0], position_noise: 0.05}
"""


def test_an_error_inside_a_long_computation_is_an_obslam_error(tmp_path):
    # Raised while the GIL is released (it crashed the interpreter before).
    scenario = tmp_path / "no-prior.yaml"
    scenario.write_text(NO_PRIOR)
    d = obslam.simulate(str(scenario))
    with pytest.raises(obslam.Error, match="has no prior"):
        obslam.refine(d)
