#!/usr/bin/env bash
# `latentwalk push` end to end on a small sweep (the Closed loop issue): its files are there and
# agree with each other, a push every controller survives and one none does, and two shards
# merged by `latentwalk merge` give exactly the single run's trials and results (run by hand,
# and as the two tasks of the Slurm job array of docs/scale_out/push_array.sbatch).
#   usage: push.sh LATENTWALK WORKDIR
set -euo pipefail
lw="$1"
work="$2"
rm -rf "$work" && mkdir -p "$work"
sweep=(--starts 1 --directions 2 --impulses 0.3,4 --methods hold,latent_am --engine bullet --after 1)
args=("${sweep[@]}" --threads 2)
"$lw" push "${args[@]}" --out "$work/single" --save-sims 2 > "$work/single.log"
"$lw" push "${args[@]}" --out "$work/shard1" --shard 1/2 > /dev/null
"$lw" push "${args[@]}" --out "$work/shard2" --shard 2/2 > /dev/null
"$lw" merge "$work/shard1" "$work/shard2" --out "$work/merged" > /dev/null
# The Slurm job array's script (docs/scale_out/), its two tasks run here as Slurm would.
script="$(dirname "$0")/../../docs/scale_out/push_array.sbatch"
for task in 0 1; do
  SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_TASK_COUNT=2 SLURM_CPUS_PER_TASK=1 LATENTWALK="$lw" PUSH_OUT="$work/slurm" \
    bash "$script" "${sweep[@]}" > /dev/null 2> "$work/slurm_$task.log"
done
"$lw" merge "$work"/slurm/shard_* --out "$work/slurm_merged" > /dev/null
for f in results.json trials.csv calibration.csv push.md fig8_push_recovery.png fig9_calibration.png; do
  [ -s "$work/single/$f" ] || { echo "FAIL: $f missing" >&2; exit 1; }
done
ls "$work"/single/sims/trial_*/sim.csv > /dev/null || { echo "FAIL: no saved sims" >&2; exit 1; }
head -1 "$work"/single/sims/trial_*/sim.csv | grep -q "push_fx,push_fy,push_fz,p_stable" || { echo "FAIL: sim.csv lacks the push columns" >&2; exit 1; }
python3 - "$work" <<'PY'
import csv, json, sys
work = sys.argv[1]
def trials(d):
    return sorted(open(f"{work}/{d}/trials.csv").read().splitlines()[1:])
single, merged = trials("single"), trials("merged")
assert len(single) == 2 * 2 * 2, f"{len(single)} trials, want 8"
assert single == merged, "merged shards differ from the single run's trials"
assert single == trials("slurm_merged"), "the Slurm array's merged shards differ from the single run's trials"
assert sorted(open(f"{work}/single/calibration.csv").read().splitlines()) == sorted(open(f"{work}/merged/calibration.csv").read().splitlines())
a, b = json.load(open(f"{work}/single/results.json")), json.load(open(f"{work}/merged/results.json"))
for key in ("success", "summary", "calibration", "methods", "impulses_mps"):
    assert a[key] == b[key], f"results.json '{key}' differs after the merge"
for method in ("hold", "latent_am"):
    cells = a["success"][method]["bullet"]
    assert cells["0.3"]["rate"] == 1.0, f"{method} did not survive a 0.3 m/s push: {cells}"
    assert cells["4"]["rate"] == 0.0, f"{method} survived a 4 m/s push: {cells}"
    assert cells["0.3"]["trials"] == 2 and 0 < cells["0.3"]["low"] < 1
rows = list(csv.DictReader(open(f"{work}/single/trials.csv")))
assert all(r["fell"] == "1" for r in rows if r["impulse_mps"] == "4")
assert 0 <= a["calibration"]["expected_calibration_error"] <= 1
print("push: 8 trials, shards merge to the single run, the small push is caught and the large one fells both")
PY
