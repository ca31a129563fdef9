#!/bin/bash
# The README's per-robot table: for each config in assets/robots/, generate (88,000 samples,
# seed 1), evaluate (Table I, 1,000 episodes), walk (three windows) and simulate it in Bullet and
# MuJoCo with the robot's shipped model, into out/robots/<robot>/, then print the figures.
# A developer tool (about a minute per robot on 2 cores), not part of .ci/run.
#   tests/robots/per_robot.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
robots=$(ls assets/robots/*.json | xargs -n1 basename | sed 's/\.json$//')
for r in $robots; do
  o=out/robots/$r
  mkdir -p "$o"
  echo "== $r"
  "$build/latentwalk" generate --robot "$r" --out "$o/dataset.lwds" > "$o/generate.log" 2>&1
  "$build/latentwalk" evaluate --robot "$r" --data "$o/dataset.lwds" --out "$o/evaluate" --no-timings > "$o/evaluate.log" 2>&1
  "$build/latentwalk" walk --robot "$r" --out "$o/walk" > "$o/walk.log" 2>&1
  for e in bullet mujoco; do
    "$build/latentwalk" simulate --robot "$r" --engine "$e" --trajectory "$o/walk/trajectory.csv" --out "$o/sim_$e" > "$o/sim_$e.log" 2>&1
  done
done
python3 - $robots <<'PY'
import json, re, sys
for r in sys.argv[1:]:
    o = f"out/robots/{r}"
    g = open(f"{o}/generate.log").read()
    seconds = re.search(r"time: ([0-9.]+) s", g).group(1)
    stable = re.search(r"all\s+\d+\s+([0-9.]+)%", g).group(1)
    e = json.load(open(f"{o}/evaluate/results.json"))
    la, ia = e["latent_am"], e["input_am"]
    w = json.load(open(f"{o}/walk/metrics.json"))
    order = re.search(r"Stances visited \(decoded geometry\): (.*)", open(f"{o}/walk.log").read()).group(1)
    print(f"{r}: generate {seconds} s, {stable} % stable")
    print("  latent-AM %.1f / %.1f %% (margin 0 / 31), feasible %.1f %%; input-AM %.1f / %.1f %%" % (
        100 * la["success_by_margin"]["0"]["p"], 100 * la["success_by_margin"]["31"]["p"], 100 * la["dyn_feasible"]["p"],
        100 * ia["success_by_margin"]["0"]["p"], 100 * ia["success_by_margin"]["31"]["p"]))
    print("  walk: %s; %.1f %% LP-stable, %.0f mm, max %.2f rad/s" % (order, 100 * w["stable_fraction_lp"], 1e3 * w["distance_m"], w["max_joint_velocity"]))
    for engine in ("bullet", "mujoco"):
        s = json.load(open(f"{o}/sim_{engine}/sim.json"))
        print("  %s: %s, slip median %.1f / max %.1f mm, %d contact breaks, attitude %.3f rad, %.0f of %.0f mm" % (
            engine, "FELL" if s["fell"] else "stayed up", 1e3 * s["slip_median_m"], 1e3 * s["slip_max_m"], s["contact_breaks"],
            s["attitude_error_max_rad"], 1e3 * s["distance_m"], 1e3 * s["plan_distance_m"]))
PY
