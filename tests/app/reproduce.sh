#!/bin/bash
# `latentwalk reproduce` on a small run (issue "Research-grade evaluation"): 2 seeds of a
# 4,000-sample dataset, 1 epoch, 20 episodes, one-window walks of 20 iterations (small enough for the sanitizer
# build: 40 episodes and 3 windows took 5.5 minutes there); then results_seeds.json and report.md checked:
# every method with mean, sd and per-seed values that agree with the per-seed results.json,
# the figures the report embeds exist, the speed-limited baselines feasible by construction.
#   usage: reproduce.sh LATENTWALK OUT
set -euo pipefail
lw=$1 out=$2
rm -rf "$out"
"$lw" reproduce --seeds 2 --samples 4000 --episodes 20 --epochs 1 --windows 1 --iterations 20 --out "$out" > "$out.log" 2>&1 || { tail -5 "$out.log"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import json, math, os, re, sys
out = sys.argv[1]
s = json.load(open(os.path.join(out, "results_seeds.json")))
assert s["seeds"] == [1, 2], s["seeds"]
methods = ["latent_am", "input_am", "stance_prototype", "stance_prototype_limited", "nearest_stable", "input_am_geometric"]
per_seed = [json.load(open(os.path.join(out, f"seed_{k}", "results.json"))) for k in (1, 2)]
for m in methods:
    assert m in s, m
    for margin in ["0", "7", "13", "19", "25", "31"]:
        e = s[m]["success_by_margin"][margin]
        values = [r[m]["success_by_margin"][margin]["p"] for r in per_seed]
        assert e["per_seed"] == values, (m, margin, e, values)
        mean = sum(values) / 2
        sd = math.sqrt(sum((v - mean) ** 2 for v in values))  # n - 1 = 1
        assert abs(e["mean"] - mean) < 1e-12 and abs(e["sd"] - sd) < 1e-12, (m, margin, e)
    assert set(s[m]["dyn_feasible_12"]) >= {"mean", "sd"}, m
for m in ["stance_prototype_limited", "nearest_stable"]:
    assert s[m]["dyn_feasible_12"]["mean"] == 1.0, (m, s[m]["dyn_feasible_12"])
assert s["stance_prototype"]["dyn_feasible_12"]["mean"] < 0.5
assert "tradeoff" in per_seed[0] and len(per_seed[0]["tradeoff"]["latent_am"]) == 5
report = open(os.path.join(out, "report.md")).read()
assert not re.search(r"\b(nan|inf)\b", report, re.I), "a figure a seed lacks must read n/a, not nan"
figures = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report)
assert "fig7_tradeoff.png" in figures, figures
for f in figures:
    assert os.path.getsize(os.path.join(out, f)) > 1000, f
for k in (1, 2):
    sim = json.load(open(os.path.join(out, f"seed_{k}", "walk", "sim.json")))
    assert sim["engine"] == "bullet" and "slip_max_m" in sim
    mujoco = json.load(open(os.path.join(out, f"seed_{k}", "walk", "sim_mujoco.json")))
    assert mujoco["engine"] == "mujoco" and "contact_breaks" in mujoco
# MuJoCo's check beside Bullet's, per seed and across seeds, and in the report's table
for part, name in (("simulation", "sim.json"), ("simulation_mujoco", "sim_mujoco.json")):
    values = [json.load(open(os.path.join(out, f"seed_{k}", "walk", name)))["slip_max_m"] for k in (1, 2)]
    assert s[part]["slip_max_m"]["per_seed"] == values, (part, s[part]["slip_max_m"], values)
assert "| MuJoCo: contact breaks |" in report and "| Bullet: contact breaks |" in report
print("reproduce: OK,", len(methods), "methods,", len(figures), "figures")
PY
