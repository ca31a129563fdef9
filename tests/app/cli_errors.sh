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
expect 2 "latentwalk: error:" -- simulate --trajectory "$work/short.csv" --engine ode
expect 2 "latentwalk: error:" -- simulate --trajectory "$work/short.csv" --tracking none
expect 2 "latentwalk: error:" -- render --trajectory a.csv --simulation b.csv
expect 1 "latentwalk: error: .*nonexistent" -- simulate --trajectory "$work/nonexistent.csv" --out "$work/sim1"
expect 1 "latentwalk: error: .*short.csv" -- simulate --trajectory "$work/short.csv" --out "$work/sim2"
expect 1 "latentwalk: error: .*garbage.csv" -- render --simulation "$work/garbage.csv" --out "$work/render1" --frame 0
expect 1 "latentwalk: error: .*short.csv.*missing column" -- render --simulation "$work/short.csv" --out "$work/render2" --frame 0
expect 1 "latentwalk: error: .*bad.lwds" -- train --data "$work/bad.lwds" --out "$work/model.lwmodel" --epochs 1
expect 1 "latentwalk: error: .*bad.lwds" -- evaluate --data "$work/bad.lwds" --out "$work/eval"
expect 1 "latentwalk: error: .*nonexistent.lwmodel" -- walk --model "$work/nonexistent.lwmodel" --out "$work/walk"

# Nothing half-written: no sim.json, model or metrics from the failed runs.
for f in sim1/sim.json sim2/sim.json model.lwmodel eval/results.json walk/metrics.json; do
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
