"""Fixtures of the Python module's tests: the module built into build/python/, the command-line
tool beside it, and outputs of that tool on the same seeds (ctest passes the paths)."""
import json
import os
import subprocess

import numpy as np
import pytest

import latentwalk as lw

CLI = os.environ.get("LATENTWALK_CLI", "build/latentwalk")
TEST_DATA = os.environ.get("LATENTWALK_TEST_DATA", "build/test-data")
OUT = os.environ.get("LATENTWALK_TEST_OUT", "build/test-python")
EPISODES = 40


def run_cli(*args):
    subprocess.run([CLI, *args], check=True, stdout=subprocess.DEVNULL)


def read_csv(path):
    """A LatentWalk CSV as {column: float64 array}."""
    with open(path) as f:
        names = f.readline().strip().split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: values[:, i] for i, name in enumerate(names)}


@pytest.fixture(scope="session")
def robot():
    return lw.Robot()


@pytest.fixture(scope="session")
def model(robot):
    return lw.Model(robot=robot)


@pytest.fixture(scope="session")
def dataset_path():
    return os.path.join(TEST_DATA, "dataset.lwds")


@pytest.fixture(scope="session")
def data(dataset_path):
    return lw.Dataset.load(dataset_path)


@pytest.fixture(scope="session")
def evaluation(dataset_path):
    """`latentwalk evaluate` on the test dataset: 40 episodes, 3 saved trajectories per method."""
    out = os.path.join(OUT, "evaluate")
    run_cli("evaluate", "--data", dataset_path, "--episodes", str(EPISODES), "--seed", "1", "--threads", "2",
            "--save-trajectories", "3", "--no-figures", "--no-timings", "--out", out)
    with open(os.path.join(out, "results.json")) as f:
        results = json.load(f)
    episodes = read_csv_episodes(os.path.join(out, "episodes.csv"))
    return {"out": out, "results": results, "episodes": episodes}


def read_csv_episodes(path):
    rows = []
    with open(path) as f:
        header = f.readline().strip().split(",")
        for line in f:
            rows.append(dict(zip(header, line.strip().split(","))))
    return rows


@pytest.fixture(scope="session")
def walk_dir():
    """The default walk of `latentwalk walk` (ctest's StudioTestWalk fixture)."""
    return os.path.join(TEST_DATA, "walk")


@pytest.fixture(scope="session")
def plan(model):
    return model.plan_walk()
