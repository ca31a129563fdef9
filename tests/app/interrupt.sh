#!/bin/bash
# Ctrl-C: an interrupted `generate` exits non-zero, says what it did not finish, and leaves the
# previous output intact (no partial or temporary file). The signal is sent only once the run has
# started its work (it has printed "Generating"), so a slow start (sanitizer build, busy machine)
# cannot make the default SIGINT action end it before the handler is installed. It is sent twice
# in quick succession, as `timeout` and a terminal's process group can deliver it: that counts once.
# Usage: interrupt.sh <latentwalk> <out-dir>
set -u
set -m  # job control: the background run keeps the default SIGINT action (not ignored)
exe=$1
out=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out" && mkdir -p "$out" || fail "cannot create $out"
printf 'previous output' > "$out/dataset.lwds"
"$exe" generate --samples 1000000 --out "$out/dataset.lwds" > "$out/stdout.txt" 2> "$out/stderr.txt" &
pid=$!
for _ in $(seq 1200); do
  grep -q "Generating" "$out/stdout.txt" && break
  kill -0 "$pid" 2> /dev/null || fail "generate ended before it started: $(cat "$out/stderr.txt")"
  sleep 0.05
done
grep -q "Generating" "$out/stdout.txt" || { kill -KILL "$pid"; fail "generate did not start within 60 s"; }
sleep 0.3
kill -INT "$pid"
kill -INT "$pid"
wait "$pid"
rc=$?
err=$(cat "$out/stderr.txt")
[ "$rc" -ne 0 ] || fail "an interrupted generate exited 0"
[ "$rc" -ne 130 ] || fail "one Ctrl-C delivered twice aborted the run (exit 130) instead of stopping it cleanly"
grep -q "interrupted" <<< "$err" || fail "no message about the interruption: $err"
[ "$(cat "$out/dataset.lwds")" = "previous output" ] || fail "the previous output was changed"
leftovers=$(find "$out" -name '*.tmp.*')
[ -z "$leftovers" ] || fail "temporary files left behind: $leftovers"
echo "interrupted cleanly (exit $rc): $(grep interrupted <<< "$err" | tail -1)"
