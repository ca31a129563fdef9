#!/usr/bin/env bash
# The one-way arrows of docs/architecture.md, checked on the sources: every project header a file in
# planner/<room>/ includes must live in a room that room may use. Prints each offending include
# and exits 1; exits 0 when every arrow points down. Also refuses a library that reads the
# environment, sets a global hook or knows the source tree's path.
#   usage: planner_layering.sh [SOURCE_DIR]
set -euo pipefail
root="${1:-$(dirname "$0")/..}"
cd "$root/planner"

# The rooms each room may include from (itself included).
declare -A allowed=(
  [util]="util"
  [robot]="util robot"
  [stability]="util robot stability"
  [data]="util robot stability data"
  [learning]="util robot stability data learning"
  [control]="util robot stability data learning control"
  [walk]="util robot stability data learning walk"
  [physics]="util robot stability data physics"
  [closed_loop]="util robot stability data learning control physics closed_loop"
)

# Which room owns each header.
declare -A owner=()
for room in "${!allowed[@]}"; do
  [ -d "$room" ] || { echo "planner/$room is missing" >&2; exit 1; }
  for h in "$room"/*.h; do owner[$(basename "$h")]=$room; done
done
for d in */; do
  room=${d%/}
  [ -n "${allowed[$room]+x}" ] || { echo "planner/$room is not a room of docs/architecture.md's layering" >&2; exit 1; }
done

bad=0
checked=0
for room in "${!allowed[@]}"; do
  for f in "$room"/*.h "$room"/*.cpp; do
    [ -e "$f" ] || continue
    while IFS= read -r header; do
      checked=$((checked + 1))
      target=${owner[$header]:-}
      if [ -z "$target" ]; then
        echo "planner/$f includes \"$header\", which is in no planner room" >&2
        bad=1
      elif [[ " ${allowed[$room]} " != *" $target "* ]]; then
        echo "planner/$f ($room) includes \"$header\" from $target: the arrow points up" >&2
        bad=1
      fi
    done < <(sed -n 's/^#include "\([^"]*\)".*/\1/p' "$f")
  done
done
[ "$checked" -gt 0 ] || { echo "no includes found: wrong directory?" >&2; exit 1; }
# The library keeps no process-wide state of its own making and knows no place on disk: it reads
# no environment variable, sets no library's global hook and bakes in no source path; the app
# passes asset paths in and installs handlers (app/common/asset_paths.h, process_setup.h).
while IFS= read -r hit; do
  echo "planner/$hit: the library reads the environment, a global hook or the source tree" >&2
  bad=1
done < <(grep -rnE 'getenv|mju_user_(warning|error)|LATENTWALK_SOURCE_DIR' --include='*.h' --include='*.cpp' . | sed 's|^\./||')
[ "$bad" -eq 0 ] && echo "planner layering: $checked includes, every arrow points down"
exit "$bad"
