#!/usr/bin/env bash
# A walk pointed at a goal, end to end (the Walk issue): `walk --goal` records the goal, the step
# per cycle, the pose reached and the error in metrics.json; `simulate` measures the engine's
# pose against the same goal in sim.json; `render` draws it (the frame differs from the same walk
# drawn without a goal). Without --model the walk makes a model of its command once, keeps it in
# --model-cache and plans with it; the same command again reuses it. Few iterations and a small,
# short-trained model: what is planned and recorded, not how well.
set -euo pipefail
cli="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
small=(--model-cache "$work/models" --model-samples 800 --model-epochs 1)
"$cli" walk --goal 0.05 0.0 0.2 --duration 2 --iterations 5 "${small[@]}" --out "$work/walk" >"$work/walk.log"
grep -q "from the goal" "$work/walk.log"
grep -q "making a model of this step" "$work/walk.log"
# The first plan's step has its model; a re-aimed plan (when the first misses) the re-aimed step's.
made=$(sed -n 's/^Planning .* with \(.*\)$/\1/p' "$work/walk.log")
case "$made" in "$work"/models/anymal_c-step*-yaw*.lwmodel) ;; *) echo "FAIL: planned with $made" >&2; exit 1 ;; esac
[ -f "$made" ]
models=$(ls "$work/models" | wc -l)
[ "$models" = "$(grep -c "making a model of this step" "$work/walk.log")" ]
"$cli" walk --goal 0.05 0.0 0.2 --duration 2 --iterations 5 "${small[@]}" --out "$work/walk_again" >"$work/walk_again.log"
if grep -q "making a model" "$work/walk_again.log"; then echo "FAIL: the cached model was made again" >&2; exit 1; fi
cmp "$work/walk/trajectory.csv" "$work/walk_again/trajectory.csv"
[ "$(ls "$work/models" | wc -l)" = "$models" ]
echo "ok: a model of each step made once ($models, the first $made) and reused"
python3 - "$work/walk/metrics.json" <<'PY'
import json, math, sys
m = json.load(open(sys.argv[1]))
assert m["windows"] == 1 and m["duration_s"] == 2.0, m
assert m["goal"] == {"x_m": 0.05, "y_m": 0.0, "yaw_rad": 0.2}, m["goal"]
r, e = m["reached"], m["goal_error"]
assert abs(e["position_m"] - math.hypot(r["x_m"] - 0.05, r["y_m"])) < 1e-9, (r, e)
assert abs(e["yaw_rad"] - abs(0.2 - r["yaw_rad"])) < 1e-9, (r, e)
assert m["plans"] in range(1, 6) and m["step_per_cycle"]["yaw_rad"] != 0, m
assert "/models/anymal_c-" in m["model"], m["model"]
print("ok: metrics.json", r, e)
PY
"$cli" simulate --trajectory "$work/walk/trajectory.csv" --out "$work/sim" >"$work/sim.log"
grep -q "from the goal" "$work/sim.log"
python3 - "$work/sim/sim.json" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
assert s["goal"]["yaw_rad"] == 0.2, s["goal"]
r, e = s["reached"], s["goal_error"]
assert abs(e["position_m"] - math.hypot(r["x_m"] - 0.05, r["y_m"])) < 1e-9, (r, e)
print("ok: sim.json", r, e)
PY
"$cli" render --trajectory "$work/walk/trajectory.csv" --frame 0 --primitives --out "$work/render" >/dev/null
mkdir -p "$work/plain"
cp "$work/walk/trajectory.csv" "$work/plain/"
"$cli" render --trajectory "$work/plain/trajectory.csv" --frame 0 --primitives --out "$work/render_plain" >/dev/null
if cmp -s "$work/render/frame_0.png" "$work/render_plain/frame_0.png"; then
  echo "FAIL: the goal is not drawn (the frame equals the one without metrics.json)" >&2
  exit 1
fi
echo "ok: render draws the goal"
