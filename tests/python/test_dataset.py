"""Datasets from Python: simulation, the folder round trip, and the command
line's errors as obslam.Error with the same message."""
import os
import subprocess

import numpy as np
import pytest

import obslam


def test_simulation_has_the_scenario_shape(paper):
    imu = paper.imu
    assert imu["gyro"].shape == (imu["t"].size, 3) and imu["accel"].shape == (imu["t"].size, 3)
    assert np.all(np.diff(imu["t"]) > 0)
    # Level flight at rest on average: the specific force is about +g up.
    assert abs(np.median(imu["accel"][:, 2]) - 9.8) < 0.5
    truth = paper.truth
    assert truth["position"].shape == (truth["t"].size, 3)
    np.testing.assert_allclose(np.linalg.norm(truth["attitude"], axis=1), 1.0, atol=1e-12)
    assert sorted(paper.landmarks["id"]) == sorted(set(paper.observations["landmark_id"]))
    assert "paper-section-6" in obslam.builtin_scenarios()


def test_the_folder_round_trip_keeps_every_array(paper, tmp_path):
    folder = str(tmp_path / "ds")
    paper.write(folder)
    again = obslam.read_dataset(folder)
    for name in ("imu", "observations", "truth", "landmarks"):
        before, after = getattr(paper, name), getattr(again, name)
        assert before.keys() == after.keys()
        for key in before:
            np.testing.assert_allclose(np.asarray(after[key], dtype=float), np.asarray(before[key], dtype=float),
                                       rtol=1e-12, atol=1e-9, err_msg=name + "." + key)
    # A folder obslam wrote is replaced on the next write.
    paper.write(folder)


def test_a_folder_obslam_did_not_write_is_never_replaced(paper, tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "notes.txt").write_text("a user's file")
    with pytest.raises(obslam.Error):
        paper.write(str(folder))
    assert (folder / "notes.txt").read_text() == "a user's file"
    assert sorted(os.listdir(folder)) == ["notes.txt"]


def cli_message(cli, *args):
    run = subprocess.run([cli, *args], capture_output=True, text=True)
    assert run.returncode == 1, run.stderr
    line = run.stderr.strip().splitlines()[-1]
    assert line.startswith("obslam: ")
    return line[len("obslam: "):]


def test_errors_carry_the_command_lines_message(paper, tmp_path, cli):
    missing = str(tmp_path / "no-such-dataset")
    with pytest.raises(obslam.Error) as error:
        obslam.read_dataset(missing)
    assert str(error.value) == cli_message(cli, "refine", "--dataset", missing, "--out", str(tmp_path / "out"))

    folder = tmp_path / "broken"
    paper.write(str(folder))
    imu = folder / "imu.csv"
    lines = imu.read_text().splitlines()
    lines[5] = lines[5].split(",")[0] + ",1.0,zero,3.0,4.0,5.0,6.0"
    imu.write_text("\n".join(lines) + "\n")
    with pytest.raises(obslam.Error) as error:
        obslam.read_dataset(str(folder))
    assert "imu.csv:6:" in str(error.value)
    assert str(error.value) == cli_message(cli, "refine", "--dataset", str(folder), "--out", str(tmp_path / "out"))

    with pytest.raises(obslam.Error) as error:
        obslam.simulate("no-such-scenario")
    assert str(error.value) == cli_message(cli, "simulate", "--scenario", "no-such-scenario", "--out",
                                           str(tmp_path / "sim"))
