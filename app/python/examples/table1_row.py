#!/usr/bin/env python3
"""One row of Table I from Python: latent-AM and input-AM from the unstable test poses
`latentwalk evaluate` starts from (same rows, same seed), judged the way it judges them, as
success by support-polygon margin beside the paper's figures; a bar chart when matplotlib is
installed. The numbers equal results.json's of `latentwalk evaluate --episodes N --seed S`.

    PYTHONPATH=build/python python3 app/python/examples/table1_row.py --data out/dataset.lwds
"""
import argparse
import sys

import numpy as np

import latentwalk as lw

PAPER = {"latent_am": [0.946, 0.938, 0.932, 0.929, 0.927, 0.926], "input_am": [0.626, 0.598, 0.584, 0.564, 0.548, 0.520]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default="out/dataset.lwds", help="dataset from `latentwalk generate`")
    parser.add_argument("--model", default=None, help="model file (default: the robot's shipped model)")
    parser.add_argument("--robot", default="anymal_c")
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--plot", default="table1_row.png", help="bar chart to write (needs matplotlib)")
    args = parser.parse_args()

    try:
        robot = lw.Robot(args.robot)
        model = lw.Model(args.model or "", robot=robot)
        data = lw.Dataset.load(args.data)
        rows = lw.episode_rows(data, episodes=args.episodes, seed=args.seed)
    except ValueError as error:
        sys.exit(f"error: {error}")
    x0, contact0 = data.x[rows], data.contact[rows]
    success = {}
    for method, space in [("latent_am", "latent"), ("input_am", "input")]:
        run = model.am(x0, space=space)
        judged = lw.judge_episodes(robot, run["x"], contact0, run["stance_probability"][:, -1])
        success[method] = judged["success_by_margin"].mean(axis=0)
        print(f"{method}: {len(rows)} episodes, median joint change {np.median(judged['joint_change']):.3f} rad, "
              f"max joint speed {judged['max_joint_velocity'].max():.1f} rad/s")
    margins = [f"{100 * m:.0f} %" for m in lw.judge_episodes(robot, x0[:1], contact0[:1])["margins"]]
    print("\n| margin | latent-AM | input-AM | paper latent-AM (ANYmal B) | paper input-AM (ANYmal B) |\n|---|---|---|---|---|")
    for k, margin in enumerate(margins):
        print(f"| {margin} | {100 * success['latent_am'][k]:.1f} % | {100 * success['input_am'][k]:.1f} % | "
              f"{100 * PAPER['latent_am'][k]:.1f} % | {100 * PAPER['input_am'][k]:.1f} % |")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no plot)")
        return
    fig, ax = plt.subplots(figsize=(8.5, 3.5))
    width = 0.2
    index = np.arange(len(margins))
    for i, (label, values) in enumerate([("latent-AM", success["latent_am"]), ("input-AM", success["input_am"]),
                                         ("paper latent-AM", PAPER["latent_am"]), ("paper input-AM", PAPER["input_am"])]):
        ax.bar(index + (i - 1.5) * width, 100 * np.asarray(values), width, label=label, alpha=1.0 if i < 2 else 0.45)
    ax.set_xticks(index, margins)
    ax.set_xlabel("support-polygon margin")
    ax.set_ylabel("success, %")
    ax.set_ylim(0, 105)
    ax.set_title(f"Disturbance rejection, {robot.display_name}, {len(rows)} episodes (seed {args.seed})")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(args.plot, dpi=120)
    print(f"wrote {args.plot}")


if __name__ == "__main__":
    main()
