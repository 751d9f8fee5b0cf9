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
