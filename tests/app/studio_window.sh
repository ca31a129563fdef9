#!/bin/bash
# The real window driven as a person drives it (issue "Studio"): latentwalk-studio under Xvfb,
# real X input events from xdotool (XTEST), and assertions on the per-frame state log
# (--state-log). A drag that makes the robot unstable, the release and latent-AM's recovery,
# a tap (0 ms hold) of every key the help lists, a stance-goal click, the wheel, the
# screenshot key, a walk planned with W (its frame rate while planning is printed), and live
# physics: L, a Ctrl+drag pull, K's push.
# Run by ctest through xvfb-run:
#   xvfb-run -a -s "-screen 0 1280x800x24" tests/app/studio_window.sh STUDIO DATASET WALK OUT
set -uo pipefail
studio=$1 data=$2 walk=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
log=$out/state.jsonl
fail() { echo "FAIL: $*"; tail -3 "$log" 2>/dev/null; kill "$pid" 2>/dev/null; exit 1; }
last() { tail -n 1 "$log"; }
field() { last | sed -n "s/.*\"$1\":\([^,}]*\).*/\1/p"; }  # a scalar of the newest frame
frame() { field frame; }
# wait_for DESCRIPTION SECONDS CONDITION...: poll the newest frame until CONDITION holds.
wait_for() {
  local what=$1 seconds=$2
  shift 2
  local until=$((SECONDS + seconds))
  while ((SECONDS < until)); do
    "$@" && return 0
    sleep 0.05
  done
  fail "$what (within $seconds s)"
}
is() { [ "$(field "$1")" = "$2" ]; }
later_than() { [ "$(frame)" -gt "$1" ] 2>/dev/null; }
tap() { xdotool key --delay 0 "$1"; }

# One window of 20 iterations for W's walk: under the sanitizers, with other tests beside it,
# one window of 200 took over 5 minutes (CI).
"$studio" --data "$data" --walk "$walk" --out "$out" --state-log "$log" --width 1280 --height 720 --plan-windows 1 --plan-iterations 20 > "$out/stdout.txt" 2>&1 &
pid=$!
wait_for "the window draws frames" 180 bash -c "[ -s '$log' ] && [ \$(tail -n1 '$log' | sed -n 's/.*\"frame\":\([0-9]*\).*/\1/p') -gt 20 ]"
read -r bx by < <(last | sed -n 's/.*"base_px":\[\([-0-9.]*\),\([-0-9.]*\)\].*/\1 \2/p')
bx=${bx%.*} by=${by%.*}
echo "window up; base at ($bx, $by)"

# The wheel over the viewport zooms.
d0=$(field camera_distance)
xdotool mousemove 300 300 click 4 click 4 click 4
wait_for "the wheel zooms in" 5 bash -c "awk -v a=\"\$(tail -n1 '$log' | sed -n 's/.*\"camera_distance\":\([0-9.]*\).*/\1/p')\" -v b=$d0 'BEGIN{exit !(a < b)}'"

# A stance-goal click: the stance picker's cell of stance 1 (LH up) at 1280 x 720.
xdotool mousemove 930 392 click 1
wait_for "the click sets stance goal 1" 5 is stance_goal 1
wait_for "AM drives the robot to stance 1" 20 bash -c "tail -n1 '$log' | grep -q '\"am_running\":false' && tail -n1 '$log' | grep -q '\"predicted_stance\":1,'"

# From that stance (LH in the air), drag the body until the LP says unstable (trying
# directions in turn: the camera decides which way the lifted foot is on screen), release,
# and latent-AM brings it back.
unstable=0
for dir in "-1 1" "1 1" "-1 -1" "1 -1" "-1 0" "1 0" "0 1" "0 -1"; do
  read -r ux uy <<< "$dir"
  read -r bx by < <(last | sed -n 's/.*"base_px":\[\([-0-9.]*\),\([-0-9.]*\)\].*/\1 \2/p')
  bx=${bx%.*} by=${by%.*}
  xdotool mousemove "$bx" "$by" mousedown 1
  wait_for "pressing on the body starts a drag" 5 is dragging true
  for step in $(seq 1 30); do
    f=$(frame)
    xdotool mousemove $((bx + 5 * ux * step)) $((by + 5 * uy * step))
    wait_for "a frame after the move" 10 later_than $((f + 1))  # drawn with the pointer there, at any frame rate
    if is lp_stable false; then unstable=1; break; fi
  done
  [ $unstable = 1 ] && break
  f=$(frame)
  xdotool mousemove "$bx" "$by"
  wait_for "a frame after the move back" 10 later_than $((f + 1))
  xdotool mouseup 1
  wait_for "a stable release starts no AM" 5 is am_running false
done
[ $unstable = 1 ] || fail "no drag of the body made the robot unstable"
echo "unstable after a drag of $((5 * step)) px towards ($ux, $uy)"
n=$(field am_starts)
xdotool mouseup 1
# Counted, not sampled: at a low frame rate AM can start and recover within one logged frame.
wait_for "the release starts AM" 10 is am_starts $((n + 1))
wait_for "latent-AM recovers a stable pose" 20 bash -c "tail -n1 '$log' | grep -q '\"am_running\":false' && tail -n1 '$log' | grep -q '\"lp_stable\":true'"
echo "recovered: $(last)"

# Every listed key, tapped with a 0 ms hold, registers (T last but one: a shown walk takes
# the viewport, so no drag after it). The pointer rests over the viewport
# (no window manager: the keyboard follows the pointer).
xdotool mousemove 300 650
check_toggle() {  # KEY FIELD ON OFF
  tap "$1"; wait_for "$1 sets $2 to $3" 5 is "$2" "$3"
  tap "$1"; wait_for "$1 sets $2 back to $4" 5 is "$2" "$4"
}
check_toggle h show_help true false
check_toggle F1 show_help true false
check_toggle i am_space '"input"' '"latent"'
check_toggle c colour_by_stance false true
check_toggle F9 recording true false
n=$(field screenshots)
tap p; wait_for "P takes a screenshot" 5 is screenshots $((n + 1))
tap F12; wait_for "F12 takes a screenshot" 5 is screenshots $((n + 2))
ls "$out"/*.png > /dev/null 2>&1 || fail "no PNG in $out after the screenshot keys"
ls "$out"/*.mp4 > /dev/null 2>&1 || fail "no video in $out after F9 twice"
n=$(field resets)
tap r; wait_for "R resets the pose" 5 is resets $((n + 1))
n=$(field am_starts)
tap space; wait_for "Space runs AM" 5 is am_starts $((n + 1))
wait_for "AM from a stable pose ends" 20 is am_running false
check_toggle t walk_playing true false
# W plans a walk on a worker thread while the window keeps drawing; the plan then plays.
n=$(field walks_planned)
tap w; wait_for "W starts planning" 10 bash -c "tail -n1 '$log' | grep -q '\"planning\":true' || [ \$(tail -n1 '$log' | sed -n 's/.*\"walks_planned\":\([0-9]*\).*/\1/p') -gt $n ]"
wait_for "the planned walk plays" 300 is walks_planned $((n + 1))
grep '"planning":true' "$log" | sed -n 's/.*"fps":\([0-9.]*\).*/\1/p' | sort -n | awk '{v[NR]=$1} END {if (NR) printf "fps while planning: min %.1f, median %.1f over %d frames\n", v[1], v[int((NR+1)/2)], NR}'

# Live physics (issue "Studio physics"): L runs the robot in Bullet; Ctrl+drag on the body pulls
# it with a spring force (the log's push_force_n), the release lets go and it stands; K pushes;
# the frame rate while physics and latent-AM run is printed; L leaves.
xdotool mousemove 300 650
tap l; wait_for "L starts live physics" 10 is physics '"bullet"'
wait_for "physics runs" 10 bash -c "awk -v t=\"\$(tail -n1 '$log' | sed -n 's/.*\"physics_time\":\([0-9.]*\).*/\1/p')\" 'BEGIN{exit !(t > 0.5)}'"
read -r bx by < <(last | sed -n 's/.*"base_px":\[\([-0-9.]*\),\([-0-9.]*\)\].*/\1 \2/p')
bx=${bx%.*} by=${by%.*}
xdotool mousemove "$bx" "$by" keydown ctrl mousedown 1
wait_for "Ctrl+press on the body grabs it" 5 is pulling true
for step in $(seq 1 12); do xdotool mousemove "$bx" $((by - 5 * step)); sleep 0.03; done
wait_for "the pull applies a force" 5 bash -c "awk -v f=\"\$(tail -n1 '$log' | sed -n 's/.*\"push_force_n\":\([0-9.]*\).*/\1/p')\" 'BEGIN{exit !(f > 20)}'"
echo "pulling: $(field push_force_n) N"
xdotool mouseup 1 keyup ctrl
wait_for "the release lets go" 5 is pulling false
sleep 2
is fell false || fail "a pull of at most 400 N felled the robot"
n=$(field pushes)
xdotool mousemove 300 650
tap k; wait_for "K pushes" 5 is pushes $((n + 1))
sleep 2
grep '"physics":"bullet"' "$log" | sed -n 's/.*"fps":\([0-9.]*\).*/\1/p' | sort -n | awk '{v[NR]=$1} END {if (NR) printf "fps in live physics: min %.1f, median %.1f over %d frames\n", v[1], v[int((NR+1)/2)], NR}'
echo "real time in live physics: x$(field real_time_factor)"
# The 3D view's resolution (the window's governor holds 30 fps): within [0.5, 1] on every frame.
scales=$(sed -n 's/.*"render_scale":\([0-9.]*\).*/\1/p' "$log" | sort -n | uniq | tr '\n' ' ')
[ -n "$scales" ] || fail "the state log has no render_scale"
awk -v s="$scales" 'BEGIN{n=split(s,v," "); for(i=1;i<=n;i++) if (v[i] < 0.5 || v[i] > 1) exit 1}' || fail "render_scale outside [0.5, 1]: $scales"
echo "3D view's resolution scales seen: $scales"
tap l; wait_for "L leaves live physics" 5 is physics false

# A goal for the walk (issue "Walk"): Shift+click on the ground in front of the robot sets it,
# Shift+drag turns its heading (the log's walk_goal, goal_m and goal_yaw).
xdotool mousemove 330 500 keydown shift mousedown 1
wait_for "Shift+click on the ground sets a goal" 5 is walk_goal true
for step in $(seq 1 6); do xdotool mousemove $((330 - 10 * step)) $((500 + 4 * step)); sleep 0.03; done
xdotool mouseup 1 keyup shift
sleep 0.3
echo "goal: $(last | sed -n 's/.*"goal_m":\(\[[^]]*\]\).*"goal_yaw":\([-0-9.]*\).*/\1 m, yaw \2 rad/p')"
awk -v y="$(field goal_yaw)" 'BEGIN{exit !(y != 0)}' || fail "the Shift+drag did not turn the goal's heading"

# Esc closes the window and the studio exits 0.
xdotool mousemove 300 650
tap Escape
for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$pid" 2>/dev/null && fail "Esc did not close the window"
wait "$pid" || fail "the studio exited with $?"
echo "PASS: $(wc -l < "$log") frames logged"
