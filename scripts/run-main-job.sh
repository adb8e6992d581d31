#!/usr/bin/env bash
# The README's main-job command: installs the dependencies, builds the release preset and runs the
# main job on its embedded default (no camera, no input files). Each step says what it did and how
# long it took.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --no-arm64
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
bin=build/release/bin

step() {  # step TITLE COMMAND...: runs the command, then prints its wall time
  echo
  echo "== $1"
  local t0 ms
  t0=$(date +%s%N)
  "${@:2}"
  ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  printf -- "-- %s: %d.%03d s\n" "$1" $((ms / 1000)) $((ms % 1000))
}

step "SIMD targets of this build" "$bin/rt-warp" --simd-targets
