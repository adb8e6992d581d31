#!/usr/bin/env bash
# The README's test command (and exactly what .ci/run calls): installs the dependencies, builds the
# release preset (which also cross-builds rt_resample for aarch64) and runs every test with ctest,
# the aarch64 suites under qemu-aarch64-static. Ends with ctest's summary line.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
cmake --preset release -DQIWARP_AARCH64_TESTS=ON >/dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs" --no-label-summary
