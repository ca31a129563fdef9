#!/usr/bin/env python3
"""The Python module's batch calls against the C++ command-line tool doing the same work
(issue "Python": within 10 %). Each pair runs the same library code on the same inputs; the
tool's figure is the time it reports for that work (or its wall time), the module's is the
wall time of the call, conversions included. Best of --repeats runs each.

    PYTHONPATH=build/python python3 app/python/examples/benchmark.py --cli build/latentwalk
"""
import argparse
import json
import os
import re
import subprocess
import tempfile
import time

import latentwalk as lw


def best(repeats, function):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return min(times), result


def cli_seconds(repeats, command, parse):
    """The tool's own figure for the work and its wall time (start-up and files included), best of the runs."""
    figures, walls = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
        walls.append(time.perf_counter() - start)
        figures.append(parse(out, walls[-1]))
    return min(figures), min(walls)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default="build/latentwalk")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    robot, model = lw.Robot(), lw.Model()
    work = tempfile.mkdtemp(prefix="lw-bench-")
    data_path = os.path.join(work, "dataset.lwds")
    rows = []

    # Dataset generation, 88,000 samples on 2 threads: the tool's own generation time.
    cli = cli_seconds(args.repeats, [args.cli, "generate", "--threads", "2", "--out", data_path],
                      lambda out, wall: float(re.search(r"time: ([0-9.]+) s", out).group(1)))
    py, data = best(args.repeats, lambda: lw.generate(robot, samples=88000, seed=1, threads=2))
    rows.append(("generate 88,000 samples, 2 threads", cli, py))

    # Latent-AM on 1,000 episodes and their judging: evaluate's results.json has the seconds of the same work.
    episode_rows = lw.episode_rows(data, episodes=1000, seed=1)
    x0, contact0 = data.x[episode_rows], data.contact[episode_rows]
    cli = cli_seconds(args.repeats, [args.cli, "evaluate", "--data", data_path, "--out", os.path.join(work, "evaluate"), "--no-figures"],
                      lambda out, wall: json.load(open(os.path.join(work, "evaluate", "results.json")))["latent_am"]["seconds"])

    def latent_am():
        run = model.am(x0, threads=2)
        return lw.judge_episodes(robot, run["x"], contact0, run["stance_probability"][:, -1])
    py, _ = best(args.repeats, latent_am)
    rows.append(("latent-AM, 1,000 episodes x 300 ticks, judged", cli, py))

    # The default walk: the tool's plan_seconds against the module's whole call.
    walk_dir = os.path.join(work, "walk")
    cli = cli_seconds(args.repeats, [args.cli, "walk", "--out", walk_dir],
                      lambda out, wall: json.load(open(os.path.join(walk_dir, "metrics.json")))["plan_seconds"])
    py, plan = best(args.repeats, lambda: model.plan_walk())
    rows.append(("walk, 3 windows x 200 iterations", cli, py))

    # Its Bullet check from the same trajectory.csv: the tool's simulated seconds over its real-time factor.
    sim_dir = os.path.join(work, "simulate")
    cli = cli_seconds(args.repeats, [args.cli, "simulate", "--trajectory", os.path.join(walk_dir, "trajectory.csv"), "--out", sim_dir],
                      lambda out, wall: (lambda j: ((j["ticks"] - 1) / 200.0 + j["settle_seconds"]) / j["real_time_factor"])(
                          json.load(open(os.path.join(sim_dir, "sim.json")))))
    py, _ = best(args.repeats, lambda: lw.simulate(robot, os.path.join(walk_dir, "trajectory.csv")))
    rows.append(("simulate the walk in Bullet", cli, py))

    print("| work | C++ tool's figure, s | tool's wall time, s | Python call, s | call / figure |\n|---|---|---|---|---|")
    for name, (cli, wall), py in rows:
        print(f"| {name} | {cli:.3f} | {wall:.3f} | {py:.3f} | {py / cli:.2f} |")


if __name__ == "__main__":
    main()
