#!/usr/bin/env bash
# The command line's error paths (the Tests issue): a bad flag is exit 2, a bad file or an
# impossible request exit 1, each with one line on stderr starting "latentwalk: error:", no
# crash, and no output file left behind. Exits 1 on the first case that does not hold.
#   usage: cli_errors.sh LATENTWALK WORKDIR
set -uo pipefail
lw="$1"
work="$2"
rm -rf "$work" && mkdir -p "$work"
failures=0

# expect CODE PATTERN -- ARGS...: exit CODE, stderr of exactly one line matching PATTERN.
expect() {
  local code="$1" pattern="$2"
  shift 3
  "$lw" "$@" > "$work/stdout" 2> "$work/stderr"
  local got=$?
  local lines
  lines=$(grep -c . "$work/stderr")  # non-empty lines (a newline first ends a progress bar)
  if [ "$got" -ne "$code" ] || [ "$lines" -ne 1 ] || ! grep -q -- "$pattern" "$work/stderr"; then
    echo "FAIL: latentwalk $* -> exit $got (want $code), $lines stderr lines (want 1) matching '$pattern':" >&2
    sed 's/^/    /' "$work/stderr" >&2
    failures=$((failures + 1))
  else
    echo "ok: latentwalk $* -> exit $got: $(cat "$work/stderr")"
  fi
}

printf 'tick,t\n0,0\n' > "$work/short.csv"
printf 'garbage\x00\x01' > "$work/garbage.csv"
echo "not a dataset" > "$work/bad.lwds"

expect 2 "latentwalk: error:" -- bogus-command
expect 2 "latentwalk: error:" -- generate --samples -5
expect 2 "latentwalk: error:" -- walk --windows 0
expect 2 "latentwalk: error:" -- walk --window-ticks 10
expect 2 "latentwalk: error:" -- walk --warm-iterations -1
expect 2 "latentwalk: error: --render-scale" -- studio --headless --render-scale 2
expect 2 "latentwalk: error: --target-fps" -- studio --headless --target-fps -1
expect 2 "latentwalk: error: --goal" -- walk --goal 1 2 --out "$work/walk1"
expect 1 "latentwalk: error: a velocity needs a duration" -- walk --velocity 0.1 0 0 --out "$work/walk2"
expect 1 "latentwalk: error: give a goal or a velocity" -- walk --goal 0.1 0 0 --velocity 0.1 0 0 --duration 4 --out "$work/walk3"
expect 1 "latentwalk: error: --step-length and a --goal" -- walk --goal 0.1 0 0 --step-length 0.2 --out "$work/walk4"
expect 1 "latentwalk: error: --windows and a --duration" -- walk --goal 0.1 0 0 --duration 4 --windows 2 --out "$work/walk5"
expect 1 "latentwalk: error: --windows and a --duration or --goal" -- walk --goal 0.1 0 0 --windows 2 --out "$work/walk7"
expect 1 "latentwalk: error: the goal needs" -- walk --goal 100 0 0 --out "$work/walk8"
expect 1 "latentwalk: error: the goal needs" -- walk --velocity 5 0 0 --duration 4 --out "$work/walk9"
expect 1 "latentwalk: error: no steady walk" -- walk --goal 0.5 0 6.2832 --out "$work/walk10"
expect 1 "latentwalk: error: a duration" -- walk --goal 0.1 0 0 --duration nan --out "$work/walk11"
expect 1 "latentwalk: error: .*finite" -- walk --goal 0.1 0 nan --out "$work/walk6"
expect 1 "latentwalk: error: --yaw-range: MIN" -- generate --yaw-range 10 5 --out "$work/gen1.lwds"
expect 2 "latentwalk: error: --lateral-range" -- generate --lateral-range 1 --out "$work/gen2.lwds"
expect 1 "latentwalk: error: --slope and --slope-range" -- generate --slope 10 --slope-range 5 --out "$work/gen3.lwds"
expect 2 "latentwalk: error: --slope" -- generate --slope 10 0 3 --out "$work/gen4.lwds"
expect 2 "latentwalk: error: --slope" -- generate --slope 45 --out "$work/gen5.lwds"
expect 1 "latentwalk: error: cannot create directory '/proc/no-cache'" -- walk --slope 3 --model-cache /proc/no-cache --out "$work/walk12"
expect 2 "latentwalk: error:" -- simulate --trajectory "$work/short.csv" --engine ode
expect 2 "latentwalk: error:" -- simulate --trajectory "$work/short.csv" --tracking none
expect 2 "latentwalk: error: --foot-placement" -- simulate --trajectory "$work/short.csv" --foot-placement 2
expect 2 "latentwalk: error: --touchdown-speed" -- simulate --trajectory "$work/short.csv" --touchdown-speed -1
expect 2 "latentwalk: error:" -- render --trajectory a.csv --simulation b.csv
expect 2 "latentwalk: error: --impulses" -- push --impulses 0.5,-1 --out "$work/push1"
expect 2 "latentwalk: error: .*duration" -- push --duration -0.1 --out "$work/push2"
expect 2 "latentwalk: error: --methods.*teleport" -- push --methods hold,teleport --out "$work/push3"
expect 2 "latentwalk: error: --directions" -- push --directions 0 --out "$work/push4"
expect 2 "latentwalk: error: .*control rate" -- push --control-hz 5000 --out "$work/push5"
expect 2 "latentwalk: error: --shard" -- push --shard 3/2 --out "$work/push6"
expect 2 "latentwalk: error: --shard" -- push --shard one --out "$work/push7"
expect 2 "latentwalk: error: --step-lift" -- push --step-lift 0 --out "$work/push9"
expect 2 "latentwalk: error: --step-duration" -- push --step-duration -1 --out "$work/push10"
"$lw" generate --samples 400 --out "$work/anymal_c.lwds" > /dev/null 2>&1
expect 1 "latentwalk: error: .*generated for anymal_c, not go1 (regenerate it with .latentwalk generate --robot go1.)" -- push --robot go1 --starts 2 --methods hold --data "$work/anymal_c.lwds" --out "$work/push11"
expect 1 "latentwalk: error: .*missing.*generate" -- push --starts 2 --methods hold --data "$work/nonexistent.lwds" --out "$work/push8"
expect 2 "latentwalk: error:" -- merge "$work/nonexistent-dir"
expect 1 "latentwalk: error: .*nonexistent" -- simulate --trajectory "$work/nonexistent.csv" --out "$work/sim1"
expect 1 "latentwalk: error: .*short.csv" -- simulate --trajectory "$work/short.csv" --out "$work/sim2"
# A walk's metrics.json names its robot: tracking or drawing it as another robot is refused.
mkdir -p "$work/go1walk" && printf 'tick,t\n0,0\n' > "$work/go1walk/trajectory.csv" && echo '{"robot": "go1"}' > "$work/go1walk/metrics.json"
expect 1 "latentwalk: error: .*is a walk of go1 (its metrics.json), not of anymal_c: give --robot go1" -- simulate --robot anymal_c --trajectory "$work/go1walk/trajectory.csv" --out "$work/sim3"
# Without --robot the walk's own robot is loaded: the error is the file's, not its robot's.
expect 1 "latentwalk: error: .*go1walk/trajectory.csv: missing column" -- simulate --trajectory "$work/go1walk/trajectory.csv" --out "$work/sim4"
expect 1 "latentwalk: error: .*is a walk of go1 (its metrics.json), not of anymal_b" -- render --robot anymal_b --trajectory "$work/go1walk/trajectory.csv" --out "$work/render3" --frame 0
expect 1 "latentwalk: error: .*garbage.csv" -- render --simulation "$work/garbage.csv" --out "$work/render1" --frame 0
expect 1 "latentwalk: error: .*short.csv.*missing column" -- render --simulation "$work/short.csv" --out "$work/render2" --frame 0
expect 1 "latentwalk: error: .*bad.lwds" -- train --data "$work/bad.lwds" --out "$work/model.lwmodel" --epochs 1
expect 1 "latentwalk: error: .*bad.lwds" -- evaluate --data "$work/bad.lwds" --out "$work/eval"
expect 1 "latentwalk: error: .*nonexistent.lwmodel" -- walk --model "$work/nonexistent.lwmodel" --out "$work/walk"

# Robots (the Any quadruped issue): unknown names, folders no config or several configs
# describe, a name and a config for different robots, a bad config value, another robot's model.
root="$(cd "$(dirname "$0")/../.." && pwd)"
sed 's/"contact_off_n": {"value": 5,/"contact_off_n": {"value": 20,/' "$root/assets/robots/anymal_c.json" > "$work/hysteresis.json"
expect 1 "latentwalk: error: unknown robot 'spot' (known: anymal_b, anymal_c, go1" -- generate --robot spot --out "$work/r1.lwds"
expect 1 "latentwalk: error: no config in assets/robots/ describes" -- generate --robot "$work" --samples 10 --out "$work/r2.lwds"
if [ -d "$root/../shared/go1_description" ] && [ -d "$root/../shared/anymal_c_simple_description" ]; then
  expect 1 "latentwalk: error: .*holds the descriptions of several robots" -- generate --robot "$root/../shared" --samples 10 --out "$work/r3.lwds"
fi
expect 1 "latentwalk: error: --robot go1 and --config .* name different robots" -- generate --robot go1 --config "$root/assets/robots/anymal_c.json" --samples 10 --out "$work/r4.lwds"
expect 1 "latentwalk: error: .*'contact_off_n' must be below 'contact_on_n'" -- generate --config "$work/hysteresis.json" --samples 10 --out "$work/r5.lwds"
expect 1 "latentwalk: error: .*was trained for robot 'anymal_c' (pass --robot anymal_c)" -- walk --robot go1 --model "$root/assets/models/anymal_c.lwmodel" --out "$work/walk2"

# Nothing half-written: no sim.json, model or metrics from the failed runs.
for f in sim1/sim.json sim2/sim.json model.lwmodel eval/results.json walk/metrics.json r1.lwds r2.lwds r3.lwds r4.lwds r5.lwds walk2/metrics.json; do
  if [ -e "$work/$f" ]; then
    echo "FAIL: a failed run left $f" >&2
    failures=$((failures + 1))
  fi
done
if ls "$work"/*.tmp* > /dev/null 2>&1; then
  echo "FAIL: temporary files left: $(ls "$work"/*.tmp*)" >&2
  failures=$((failures + 1))
fi
[ "$failures" -eq 0 ] && echo "all CLI error cases hold"
exit $((failures > 0))
