"""Push recovery from Python (the Closed loop issue): lw.push gives `latentwalk push`'s figures,
lw.push_trials mapped over a two-worker dask.distributed LocalCluster merges to exactly the
single-process run, and lw.simulate runs one closed-loop push with its per-tick columns."""
import json
import os

import pytest

import latentwalk as lw
from conftest import OUT, run_cli

SWEEP = dict(starts=2, directions=2, impulses=[0.3, 4.0], methods=["hold", "latent_am"], engines=["bullet"])
SETTINGS = dict(starts=2, seed=1, after=1.0)
_LOADED = {}


def run_chunk(dataset_path, chunk):
    """What a cluster worker runs: it loads the model and the dataset itself (once per process;
    the library's objects do not travel between processes) and runs its share of the trials."""
    if dataset_path not in _LOADED:
        _LOADED[dataset_path] = (lw.Model(), lw.Dataset.load(dataset_path))
    model, data = _LOADED[dataset_path]
    return lw.push_trials(model, chunk, dataset=data, threads=1, **SETTINGS)


def test_push_is_the_cli_push(model, data, dataset_path):
    out = os.path.join(OUT, "push")
    run_cli("push", "--starts", "2", "--directions", "2", "--impulses", "0.3,4", "--methods", "hold,latent_am",
            "--engine", "bullet", "--after", "1", "--data", dataset_path, "--out", out)
    with open(os.path.join(out, "results.json")) as f:
        cli = json.load(f)
    figures = lw.push(model, data, starts=2, directions=2, impulses=[0.3, 4.0], methods=["hold", "latent_am"],
                      engine="bullet", after=1.0)
    for key in ("success", "summary", "calibration", "methods", "engines", "impulses_mps"):
        assert figures[key] == cli[key], key
    assert figures["success"]["hold"]["bullet"]["0.3"]["rate"] == 1.0
    assert figures["success"]["hold"]["bullet"]["4"]["rate"] == 0.0


def test_push_trials_on_a_dask_cluster_equal_the_single_process_run(model, data, dataset_path):
    distributed = pytest.importorskip("distributed")
    trials = lw.push_sweep(**SWEEP)
    assert [t["trial"] for t in trials] == list(range(16))
    single = lw.push_trials(model, trials, dataset=data, threads=2, **SETTINGS)

    # Two workers (in this process: push_trials releases the GIL); each runs every other trial.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        futures = client.map(run_chunk, [dataset_path, dataset_path], [trials[0::2], trials[1::2]], pure=False)
        gathered = [r for chunk in client.gather(futures) for r in chunk]
    gathered.sort(key=lambda r: r["trial"])
    # Compared as JSON text: a fallen trial's time to stable is NaN, which equals nothing in Python.
    assert json.dumps(gathered, sort_keys=True) == json.dumps(single, sort_keys=True)
    assert lw.push_results(model, gathered) == lw.push_results(model, single)


def test_simulate_runs_one_closed_loop_push(robot, model):
    sim = lw.simulate(robot, None, controller="latent_am", model=model, push=(0.3, 0.0), settle=0.3)
    assert sim["success"] and not sim["fell"]
    assert sim["push_fx"].max() > 100 and sim["push_fx"][-1] == 0
    assert sim["p_stable"].min() >= 0
    hard = lw.simulate(robot, None, controller="hold", push=(4.0, 1.5708), settle=0.3, randomize=3)
    assert hard["fell"] and "model_mismatch" in hard
    with pytest.raises(ValueError):
        lw.simulate(robot, None, controller="latent_am", push=(0.3, 0.0))  # no model
    with pytest.raises(ValueError):
        lw.simulate(robot, None, controller="teleport")
    with pytest.raises(ValueError):
        lw.push_trials(model, [{"trial": 0}])
    with pytest.raises(ValueError):
        lw.push_sweep(impulses=[-1.0])
