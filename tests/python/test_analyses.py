"""Observability and gauges from Python, asserted by directions: the
translations of the whole world lie in the returned null-space bases."""
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import obslam


def angle_to_span(d, basis):
    """Angle between vector d and the span of the orthonormal basis [rad]."""
    d = d / np.linalg.norm(d)
    return float(np.arcsin(min(1.0, np.linalg.norm(d - basis @ (basis.T @ d)))))


def translation(axis, states, landmarks, state_size=9, offset=0, extra=0):
    """The world translated along axis: dp of every state, dm of every landmark."""
    v = np.zeros(states * state_size + extra + 3 * landmarks)
    for k in range(states):
        v[offset + k * state_size + axis] = 1.0
    for l in range(landmarks):
        v[states * state_size + extra + 3 * l + axis] = 1.0
    return v


def test_scenario_observability_null_spaces_by_direction():
    r = obslam.observability(scenario="paper-section-6")
    tv, pwcs = r["time_varying_null_space"], r["pwcs_null_space"]
    landmarks = len(r["landmarks"])
    assert tv.shape == (9 + 3 * landmarks, 4) and pwcs.shape == (9 + 3 * landmarks, 3)
    np.testing.assert_allclose(tv.T @ tv, np.eye(4), atol=1e-10)
    for axis in range(3):
        d = translation(axis, 1, landmarks)
        assert angle_to_span(d, tv) < 1e-6 and angle_to_span(d, pwcs) < 1e-6
    # PWCS over-reports yaw: its null space lies inside the time-varying one.
    assert np.linalg.svd(tv.T @ pwcs, compute_uv=False).min() > 1 - 1e-10
    assert r["time_varying"]["nullity"] == 4 and r["pwcs"]["nullity"] == 3


def test_observability_with_biases_holds_the_tilt_bias_pairs():
    """At constant attitude the world tilted about nav y, with the constant
    accelerometer bias change C0^T (g x a) that hides it, is a null direction
    of the TOM with bias errors; the tilt alone is not."""
    r = obslam.observability(scenario="paper-case-2", biases="constant")
    n = r["with_biases_null_space"]
    landmarks = len(r["landmarks"])
    assert n.shape == (15 + 3 * landmarks, 6)
    assert "pitch_accel_bias" in r["with_biases"]["null_space"]
    scenario_p0 = np.array([0.0, 0.0, 100.0])  # paper-case-2's initial state: level, v0 = (0, 0.1, 0)
    v0 = np.array([0.0, 0.1, 0.0])
    marks = {1: np.array([0.0, 10.0, 0.0]), 2: np.array([100.0, 20.0, 0.0])}
    a = np.array([0.0, 1.0, 0.0])
    g = np.array([0.0, 0.0, -9.81])
    tilt = np.zeros(15 + 3 * landmarks)
    tilt[0:3], tilt[3:6], tilt[6:9] = np.cross(a, scenario_p0), np.cross(a, v0), -a
    for i, lid in enumerate(r["landmarks"]):
        tilt[15 + 3 * i: 18 + 3 * i] = np.cross(a, marks[lid])
    alone = tilt.copy()
    tilt[9:12] = np.cross(g, a)  # C0 = I
    assert angle_to_span(tilt, n) < 1e-6
    assert angle_to_span(alone, n) > 1e-3
    with pytest.raises(ValueError, match="consistent attitude sign"):
        obslam.observability(scenario="paper-case-2", biases="constant", sign="paper")
    assert "with_biases" not in obslam.observability(scenario="paper-case-2")


def test_dataset_observability_and_errors(paper):
    r = obslam.observability(dataset=paper)
    assert r["time_varying"]["nullity"] == 4
    with pytest.raises(ValueError, match="one of them"):
        obslam.observability()
    with pytest.raises(ValueError, match="sign must be consistent or paper"):
        obslam.observability(scenario="paper-section-6", sign="other")


def test_gauge_of_a_dataset_names_and_returns_the_free_directions(paper):
    g = obslam.gauge(paper, gauge="free", biases="none")
    status = {e["name"]: e["status"] for e in g["gauges"]}
    assert [status[n] for n in ("translation_x", "translation_y", "translation_z", "yaw")] == ["free"] * 4
    assert status["roll"] == "fixed" and status["pitch"] == "fixed"
    N = g["data_null_space"]
    assert N.shape[1] == 4
    for axis in range(3):
        assert angle_to_span(translation(axis, g["keyframes"], g["landmarks"]), N) < 1e-6
    # As posed with the default prior gauge, nothing is free.
    assert obslam.gauge(paper, biases="none")["posed_null_space"].shape[1] == 0
    with pytest.raises(ValueError, match="at must be solution or initial"):
        obslam.gauge(paper, at="midway")


def test_the_readme_example_runs_and_draws(tmp_path):
    readme = open(os.path.join(os.environ["OBSLAM_SOURCE_DIR"], "README.md")).read()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert blocks, "README has no python example"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=os.path.dirname(obslam.__file__))
    run = subprocess.run([sys.executable, "-c", blocks[0]], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "paper_position_error.png").stat().st_size > 1000
