#!/usr/bin/env bash
# A robot config's stance tracker defaults (tracking.stance_settings; Go1 follows its standing
# feet with feet_following 0.5, ANYmal C keeps the table's 0): `simulate` runs with them, a flag
# the user gives wins over them, a flag not given leaves them, and a config naming no setting of
# the table, a value out of its range or a fraction for a whole number is refused with one error
# line naming the file, when the robot loads.
#   usage: robot_stance_settings.sh LATENTWALK WORKDIR
set -euo pipefail
cli="$1"
work="$2"
rm -rf "$work" && mkdir -p "$work"
"$cli" walk --robot go1 --windows 1 --iterations 5 --out "$work/go1" >/dev/null 2>&1
"$cli" walk --windows 1 --iterations 5 --out "$work/anymal" >/dev/null 2>&1
sim() { local out="$1"; shift; "$cli" simulate --settle 0.1 --end-hold 0.1 --out "$work/$out" "$@" >/dev/null; }
sim go1_default --trajectory "$work/go1/trajectory.csv"
sim go1_off --trajectory "$work/go1/trajectory.csv" --feet-following 0
sim go1_base_kp --trajectory "$work/go1/trajectory.csv" --base-kp 150
sim anymal --trajectory "$work/anymal/trajectory.csv"
python3 - "$work" <<'PY'
import json, sys
def stance(name):
    return json.load(open(f"{sys.argv[1]}/{name}/sim.json"))["stance_tracking"]
assert stance("go1_default")["feet_following"] == 0.5, stance("go1_default")
assert stance("go1_off")["feet_following"] == 0.0, "the flag given wins over the config"
assert stance("go1_base_kp")["feet_following"] == 0.5 and stance("go1_base_kp")["base_position_kp"] == 150.0, \
    "another flag leaves the config's setting"
assert stance("anymal")["feet_following"] == 0.0, stance("anymal")
print("ok: Go1 follows its feet by its config (0.5), --feet-following 0 turns it off, ANYmal C 0")
PY
config="$(dirname "$0")/../../assets/robots/go1.json"
bad() {
  python3 - "$config" "$work/bad.json" "$1" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
c["tracking"]["stance_settings"] = json.loads(sys.argv[3])
json.dump(c, open(sys.argv[2], "w"))
PY
  if "$cli" simulate --robot go1 --config "$work/bad.json" --trajectory "$work/go1/trajectory.csv" --out "$work/bad_sim" \
      >/dev/null 2>"$work/stderr"; then
    echo "FAIL: a config with stance_settings $1 was accepted" >&2; exit 1
  fi
  [ "$(grep -c . "$work/stderr")" = 1 ] && grep -q "latentwalk: error: .*$2" "$work/stderr" || { cat "$work/stderr" >&2; exit 1; }
  [ ! -e "$work/bad_sim/sim.json" ]
  echo "ok: refused: $(grep . "$work/stderr")"
}
bad '{"no_such_setting": {"value": 1}}' "bad.json: tracking.stance_settings: no setting 'no_such_setting'"
bad '{"feet_following": {"value": 2}}' "bad.json: tracking.stance_settings: feet_following must be in \[0, 1\], not 2"
bad '{"touchdown_search_ticks": {"value": 30.5}}' "bad.json: tracking.stance_settings: touchdown_search_ticks must be a whole number, not 30.5"
