"""Shared fixtures: the paper's Section-6 flight, simulated once per session."""
import os

import pytest

import obslam


@pytest.fixture(scope="session")
def paper():
    return obslam.simulate("paper-section-6", seed=3)


@pytest.fixture(scope="session")
def cli():
    """The obslam executable of the same build (build/obslam)."""
    path = os.path.join(os.path.dirname(os.path.dirname(obslam.__file__)), "obslam")
    if not os.path.exists(path):
        pytest.skip("no obslam executable next to the module's build folder: " + path)
    return path
