#!/bin/bash
# Mutation testing of the suite (the Tests issue): each tests/mutants/*.patch is a deliberate
# one-line bug. This copies the tracked files to a scratch tree, builds it once (Release, as
# ./setup.sh test does), checks that the unmutated suite passes, then for each mutant applies
# the patch, rebuilds incrementally, runs ctest and records which tests failed, and reverts.
# Every mutant must be caught by at least one test; the script prints a Markdown table (for
# docs/experiments.md) and exits 1 if a mutant survived or did not build.
# A developer tool, not part of .ci/run: about 8 min for the first build, then 1-3 min per mutant.
#   tests/mutants/run.sh [MUTANT.patch ...]       (default: all of tests/mutants/*.patch)
# Environment: LATENTWALK_MUTANTS_DIR (scratch, default /tmp/latentwalk-mutants), JOBS (2).
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${LATENTWALK_MUTANTS_DIR:-/tmp/latentwalk-mutants}
jobs=${JOBS:-2}
src=$work/src
build=$work/build
patches=("$@")
[ ${#patches[@]} -eq 0 ] && patches=("$root"/tests/mutants/*.patch)
# The robot descriptions live beside the real checkout, not beside the scratch copy.
export LATENTWALK_ROBOT_PATH="$root/../shared${LATENTWALK_ROBOT_PATH:+:$LATENTWALK_ROBOT_PATH}"

mkdir -p "$src" "$build"
echo "== copying the tracked files of $root to $src"
rm -rf "$src"/*
git -C "$root" ls-files -z | (cd "$root" && tar --null -T - -cf -) | tar -C "$src" -xf -
echo "== building (Release) in $build"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" 2>&1 || { echo "configure failed: $work/configure.log"; exit 1; }
cmake --build "$build" -j "$jobs" > "$work/build.log" 2>&1 || { echo "build failed: $work/build.log"; exit 1; }

run_suite() {  # $1: log file; prints the names of the failed tests, one per line
  ctest --test-dir "$build" -j "$jobs" -E StudioMonkey --timeout 600 > "$1" 2>&1
  sed -n '/The following tests FAILED:/,$p' "$1" | grep -E '^\s+[0-9]+ - ' | sed -E 's/^\s+[0-9]+ - ([^ ]+).*/\1/'
}

echo "== the unmutated suite"
baseline=$(run_suite "$work/baseline.log")
if [ -n "$baseline" ]; then
  echo "the unmutated suite fails ($work/baseline.log):"; echo "$baseline"; exit 1
fi

table="| mutant | file | tests that caught it |\n|---|---|---|\n"
survived=0
for p in "${patches[@]}"; do
  name=$(basename "$p" .patch)
  file=$(grep -m1 '^+++ b/' "$p" | sed 's#^+++ b/##')
  echo "== $name ($file)"
  if ! patch -s -p1 -d "$src" < "$p"; then echo "   does not apply"; survived=1; continue; fi
  if ! cmake --build "$build" -j "$jobs" > "$work/$name.build.log" 2>&1; then
    echo "   does not build ($work/$name.build.log)"; survived=1
    table+="| $name | \`$file\` | does not build |\n"
  else
    caught=$(run_suite "$work/$name.ctest.log")
    n=$(printf '%s' "$caught" | grep -c . || true)
    if [ "$n" -eq 0 ]; then
      echo "   SURVIVED"; survived=1
      table+="| $name | \`$file\` | **none: survived** |\n"
    else
      shown=$(printf '%s\n' "$caught" | head -4 | paste -sd, - | sed 's/,/, /g')
      [ "$n" -gt 4 ] && shown+=", ..."
      echo "   caught by $n tests: $shown"
      table+="| $name | \`$file\` | $n: $shown |\n"
    fi
  fi
  patch -s -R -p1 -d "$src" < "$p" || { echo "cannot revert $name"; exit 1; }
done
cmake --build "$build" -j "$jobs" > "$work/restore.log" 2>&1
echo
printf "$table"
exit $survived
