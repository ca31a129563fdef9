#!/usr/bin/env bash
# LatentWalk set-up on Debian 12: installs the missing Debian packages, configures and builds,
# then runs the main job (default) or the test suite (`./setup.sh test`).
#   ./setup.sh          build, then the whole tool on the default model (assets/models/anymal_c.lwmodel):
#                       generate the dataset, the disturbance-rejection experiment (Table I and
#                       figures), a planned walk, its Bullet check, push recovery in the loop, a
#                       rendered video, and the studio
#                       (a window when $DISPLAY is set, otherwise its headless demo); outputs in out/
#   ./setup.sh test     build, then run every test with ctest
# Both build the same way (Release, unity, warnings as errors): the second compiles nothing.
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-main}"

packages=(build-essential cmake pkg-config libeigen3-dev liburdfdom-dev coinor-libclp-dev libbullet-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev pybind11-dev python3-dev python3-numpy python3-pytest libbenchmark-dev libspectra-dev libassimp-dev libmeshoptimizer-dev
          libmujoco-dev libosmesa6-dev libopencv-dev libglfw3-dev libimgui-dev libstb-dev xvfb xauth xdotool python3-distributed)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "Installing Debian packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
# One configuration for both commands (warnings as errors in both), so that `./setup.sh test`
# after `./setup.sh` compiles nothing it need not.
build() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DLATENTWALK_WERROR=ON > /dev/null
  cmake --build build -j "$jobs"
}
case "$mode" in
  main)
    build
    lw=./build/latentwalk
    echo "== 1/7 dataset (paper IV-A)"
    $lw generate --threads "$jobs" --out out/dataset.lwds
    echo "== 2/7 disturbance rejection with the default model assets/models/anymal_c.lwmodel (paper IV-C)"
    $lw evaluate --data out/dataset.lwds --out out/evaluate --save-trajectories 3 --threads "$jobs"
    echo "== 3/7 walk planned in latent space (paper IV-D)"
    $lw walk --out out/walk --threads "$jobs"
    echo "== 4/7 the walk tracked in Bullet"
    $lw simulate --trajectory out/walk/trajectory.csv --out out/simulate
    echo "== 5/7 push recovery in Bullet and MuJoCo: latent-AM, hold, input-AM and nearest stable pose in the loop"
    $lw push --data out/dataset.lwds --out out/push --threads "$jobs" --save-sims 4
    echo "== 6/7 video of the walk"
    $lw render --trajectory out/walk/trajectory.csv --out out/render --no-png
    echo "== 7/7 studio"
    if $lw studio --help > /dev/null 2>&1; then $lw studio --data out/dataset.lwds --out out/demo; fi
    ;;
  test)
    build
    ctest --test-dir build --output-on-failure -j "$jobs"
    ;;
  *)
    echo "usage: ./setup.sh [main|test]" >&2
    exit 2
    ;;
esac
