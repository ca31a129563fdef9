#!/bin/bash
# `latentwalk bench` times the physics of a walk in both engines and writes the figures to JSON;
# a missing walk is skipped with a line that says so. Usage: bench.sh LATENTWALK WALK_CSV OUT_DIR
set -euo pipefail
lw=$1 walk=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
# (20 iterations a window: what is timed and reported, not how well it walks; the sanitizer build
# plans every walk about 20 times slower)
"$lw" bench --repeats 5 --simulate-repeats 1 --walk-repeats 1 --walk-iterations 20 --trajectory "$walk" --json "$out/bench.json" \
  --towr-walk --model-cache "$out/models" --model-samples 800 --model-epochs 1 > "$out/stdout.txt"
grep -q '^bullet ' "$out/stdout.txt" || { echo "no Bullet row in the table"; exit 1; }
grep -q '^mujoco ' "$out/stdout.txt" || { echo "no MuJoCo row in the table"; exit 1; }
for engine in bullet mujoco; do
  # each engine's entry carries a positive real time factor and step time
  row=$(tr -d '\n ' < "$out/bench.json" | grep -o "{[^{}]*\"engine\":\"$engine\"[^{}]*}") || { echo "no $engine entry in bench.json"; exit 1; }
  for key in real_time_factor_median real_time_factor_min step_us_median; do
    value=$(echo "$row" | grep -o "\"$key\":[0-9.eE+-]*" | cut -d: -f2)
    awk -v v="$value" 'BEGIN { exit !(v > 0) }' || { echo "$engine $key is '$value', not positive"; exit 1; }
  done
done
# the closed loop: a control tick of latent-AM timed, and push trials against real time
grep -q '^closed loop: latent_am tick, 1 AM step' "$out/stdout.txt" || { echo "no closed-loop latent-AM row"; exit 1; }
factor=$(tr -d '\n ' < "$out/bench.json" | grep -o '"latent_am(bullet)":[0-9.eE+-]*' | cut -d: -f2)
awk -v v="$factor" 'BEGIN { exit !(v > 0) }' || { echo "latent_am (bullet) push real time factor is '$factor'"; exit 1; }
# the walk's planning: seconds per metre walked, beside TOWR's
grep -q '^walk plan, 3 windows' "$out/stdout.txt" || { echo "no walk-planning row"; exit 1; }
per_metre=$(tr -d '\n ' < "$out/bench.json" | grep -o '"seconds_per_metre":[0-9.eE+-]*' | cut -d: -f2)
awk -v v="$per_metre" 'BEGIN { exit !(v > 0) }' || { echo "walk planning seconds per metre is '$per_metre'"; exit 1; }
# TOWR's walk, planned with the model of its step (a small one here, made in the cache): its
# 0.4 m a cycle at 2 s windows picks the 1.5 s windows, 0.3 m a cycle
grep -q "^TOWR's walk (0.6 m in 6 s), 4 windows" "$out/stdout.txt" || { echo "no row for TOWR's walk at 4 windows"; exit 1; }
ls "$out"/models/anymal_c-step0.300-*.lwmodel > /dev/null || { echo "no model of TOWR's step in the cache"; exit 1; }
ls "$out"/models/anymal_c-step0.400-*.lwmodel > /dev/null || { echo "no model of the faster cadence's step in the cache"; exit 1; }
python3 - "$out/bench.json" <<'PY' || exit 1
import json, sys
towr = json.load(open(sys.argv[1]))["towr_walk"]
assert towr["plans"] in range(1, 6) and towr["windows"] == 4 and towr["window_ticks"] == 300, "TOWR's walk in bench.json: %s" % towr
fast = towr["at_faster_cadence"]  # straight at 1.5 s a window, warm-started: timed, walked, judged
assert fast["plan_seconds_median"] > 0 and fast["seconds_per_metre"] > 0 and fast["distance_m"] > 0, fast
assert 0 <= fast["stable_fraction_lp"] <= 1 and "step0.400" in fast["model"] and fast["knot_ticks"] == 3, fast
PY
grep -q "^TOWR's walk at 1.5 s a window (.*--iterations 20 .*--warm-iterations 20 --knot-ticks 3" "$out/stdout.txt" || { echo "no row for TOWR's walk at the faster cadence"; exit 1; }
"$lw" bench --repeats 5 --walk-repeats 0 --trajectory "$out/none.csv" > "$out/skipped.txt"
grep -q "No walk at $out/none.csv" "$out/skipped.txt" || { echo "a missing walk is not reported"; exit 1; }
if grep -q '^bullet ' "$out/skipped.txt"; then echo "a missing walk was timed"; exit 1; fi
echo "bench: physics timed in both engines, a missing walk skipped"
