#!/usr/bin/env bash
# LatentWalk set-up on Debian 12: installs the missing Debian packages, configures and builds,
# then runs the main job (default) or the test suite (`./setup.sh test`).
#   ./setup.sh          build, then generate the dataset (out/dataset.lwds) and print its summary
#   ./setup.sh test     build (warnings as errors), then run every test with ctest
set -euo pipefail
cd "$(dirname "$0")"
mode="${1:-main}"

packages=(build-essential cmake pkg-config libeigen3-dev liburdfdom-dev coinor-libclp-dev libbullet-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev)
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
case "$mode" in
  main)
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
    cmake --build build -j "$jobs"
    ./build/latentwalk generate --threads "$jobs" --out out/dataset.lwds
    ;;
  test)
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLATENTWALK_WERROR=ON > /dev/null
    cmake --build build -j "$jobs"
    ctest --test-dir build --output-on-failure -j "$jobs"
    ;;
  *)
    echo "usage: ./setup.sh [main|test]" >&2
    exit 2
    ;;
esac
