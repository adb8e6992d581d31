#!/usr/bin/env bash
# The README's test command (and exactly what .ci/run calls): installs the dependencies, then runs
# two stages and ends with one summary line for both (exit 0 only when both pass):
#
#  1. release: builds the release preset (which also cross-builds rt_resample for aarch64) and
#     runs every test with ctest, the aarch64 suites under qemu-aarch64-static.
#  2. sanitizers: ONE build of the `fuzz` preset (clang 14, everything under ASan+UBSan without
#     recovery, docs/fuzzing.md) in build/fuzz, of only what the stage runs: the unit suites, the
#     tools their tests run and the fuzz_* targets. Then (a) ctest over that tree, skipping only
#     what cannot run under the sanitizers (listed below, with the reason), with every sanitizer
#     report fatal: reports go to build/fuzz/sanitizer-reports/ (so a test that hides a tool's
#     stderr cannot hide one) and any report fails the stage; (b) scripts/fuzz.sh 20: every fuzz
#     target over its corpus, then 20 s of fuzzing each (21 targets, 2 at a time: ~4 min; 30 s
#     each took 5m46s, and the whole .ci/run must stay well under 45 min on 2 cores: the hours of
#     fuzzing are the long campaign's, docs/fuzzing.md).
#
# QIWARP_CI_STAGES=release or =sanitizers runs one stage only (default: both);
# QIWARP_SANITIZER_BUILD=DIR puts the sanitizer stage's build in DIR (default build/fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
stages=${QIWARP_CI_STAGES:-release sanitizers}
start=$SECONDS
summary=() failed=0

# Minutes and seconds of an elapsed time in seconds.
mmss() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }
# Runs a command with its output (stdout and stderr) shown and copied to LOG; returns its status.
# (The stages run in `|| failed=1`, where errexit is off: every status is checked by hand.)
logged() {
  local log=$1
  shift
  { "$@"; echo $? > "$log.rc"; } 2>&1 | tee "$log"
  return "$(cat "$log.rc")"
}

release_stage() {
  local t0=$SECONDS log=build/release/ci-ctest.log
  if ! cmake --preset release -DQIWARP_AARCH64_TESTS=ON >/dev/null || ! cmake --build --preset release -j "$jobs"; then
    summary+=("release: the build failed")
    return 1
  fi
  local built=$SECONDS rc=0
  logged "$log" ctest --preset release -j "$jobs" --no-label-summary || rc=1
  local line
  line=$(grep -m1 'tests passed, ' "$log" || echo "no ctest summary")
  summary+=("release: ${line} (build $(mmss $((built - t0))), tests $(mmss $((SECONDS - built))))")
  return $rc
}

# What the sanitizer stage does not run, and why (a test is skipped when its labels or its command
# say it belongs to one of these):
#  - label vm: boots a kernel under qemu (software emulation, minutes) with a guest binary that
#    would need the ASan runtime inside its initramfs; the release stage runs it.
#  - label soak: ASan's quarantine holds freed memory back (up to 256 MB), so the soak's RSS
#    growth says nothing under it; the release stage runs it.
#  - tools run under `ulimit -v` (tests/meshfix_vol/expect_bounded.cmake, rt_hostile_inputs_tests):
#    ASan reserves terabytes of shadow address space at startup, so a sanitized tool cannot start
#    under an address-space limit; the release stage runs them, and the fuzz targets cover the
#    same parsers under the sanitizers.
#  - meshfix_vol_cli_batch_crash: sends SIGSEGV to a child on purpose (a file's run must fail
#    alone); ASan's SEGV handler turns that signal into a report and exit 99 instead of the death by
#    signal the test checks; the release stage runs it.
# Not even configured by the fuzz preset (CMakePresets.json says why): GStreamer and Python (their
# modules are loaded by uninstrumented processes), the aarch64 cross suites, the package test.
# Prints "SKIP_REGEX<TAB>TARGETS": a ctest -E regex of the skipped tests and the build targets the
# rest need (the executables their commands name in DIR/bin, and every fuzz_* target), and the
# number of skipped tests on stderr.
sanitizer_plan() {
  ctest --test-dir "$1" --show-only=json-v1 2>/dev/null | /usr/bin/python3 -c '
import json, os, re, sys
build = sys.argv[1]
bin_re = re.compile(re.escape(os.path.join(build, "bin")) + r"/([A-Za-z0-9_.+-]+)")
# The executables each test names, from the CTestTestfile.cmake files (ctest leaves the command
# of a test out of its JSON while the executable is not built yet).
uses = {}
for root, _, files in os.walk(build):
    if "CTestTestfile.cmake" in files:
        for line in open(os.path.join(root, "CTestTestfile.cmake")):
            m = re.match(r"add_test\(\[=\[(.*?)\]=\]", line)
            if m:
                uses[m[1]] = (set(bin_re.findall(line)), line)
skip, targets = [], set()
for t in json.load(sys.stdin)["tests"]:
    labels = next((p["value"] for p in t.get("properties", []) if p["name"] == "LABELS"), [])
    exes, line = uses.get(t["name"], (set(), ""))
    if {"vm", "soak"} & set(labels) or "expect_bounded.cmake" in line or "ulimit -v" in line \
            or t["name"] in ("rt_hostile_inputs_tests", "meshfix_vol_cli_batch_crash"):
        skip.append(t["name"])
    else:
        targets |= exes
for f in os.listdir(os.path.join(build, "fuzz-targets")):
    targets.add("fuzz_" + f[:-len(".corpus")])
regex = "^(" + "|".join(re.escape(n) for n in skip) + ")$" if skip else "^$"
print(regex + "\t" + " ".join(sorted(targets)))
print(len(skip), file=sys.stderr)
' "$1"
}

sanitizers_stage() {
  local t0=$SECONDS dir=${QIWARP_SANITIZER_BUILD:-build/fuzz}
  case "$dir" in /*) ;; *) dir=$PWD/$dir ;; esac
  local reports=$dir/sanitizer-reports log=$dir/ci-ctest.log
  local plan skip targets nskip
  if ! cmake --preset fuzz -B "$dir" >/dev/null || ! plan=$(sanitizer_plan "$dir" 2>"$dir/ci-skip-count"); then
    summary+=("sanitizers: configuring the fuzz preset failed")
    return 1
  fi
  nskip=$(cat "$dir/ci-skip-count")
  skip=${plan%%$'\t'*} targets=${plan#*$'\t'}
  # shellcheck disable=SC2086  # the target list is split on purpose
  if ! cmake --build "$dir" -j "$jobs" --target $targets; then
    summary+=("sanitizers: the build failed")
    return 1
  fi
  local built=$SECONDS rc=0
  rm -rf "$reports" && mkdir -p "$reports"
  # halt_on_error: the first report ends the process (UBSan is compiled without recovery too);
  # exitcode 99, so a test that expects exit 1 or 2 from a tool cannot pass on a report.
  local common="halt_on_error=1:exitcode=99:log_path=$reports/report"
  ASAN_OPTIONS="$common:detect_leaks=1" UBSAN_OPTIONS="$common:print_stacktrace=1" \
    logged "$log" ctest --test-dir "$dir" -j "$jobs" -E "$skip" --output-on-failure --no-label-summary || rc=1
  local tested=$SECONDS nreports
  nreports=$(find "$reports" -type f | wc -l)
  if [ "$nreports" -gt 0 ]; then
    rc=1
    echo "sanitizers: $nreports sanitizer report(s) in $reports:" >&2
    for f in "$reports"/*; do echo "== $f" >&2; head -n 30 "$f" >&2; done
  fi
  local fuzz_line
  logged "$dir/ci-fuzz.log" bash scripts/fuzz.sh 20 --build "$dir" --jobs "$jobs" || rc=1
  fuzz_line=$(grep -m1 '^fuzz.sh: ' "$dir/ci-fuzz.log" || echo "fuzz.sh: no summary")
  local line
  line=$(grep -m1 'tests passed, ' "$log" || echo "no ctest summary")
  summary+=("sanitizers (ASan+UBSan): ${line}, ${nskip} skipped (vm, soak, ulimit -v), ${nreports} sanitizer reports; ${fuzz_line#fuzz.sh: } (build $(mmss $((built - t0))), tests $(mmss $((tested - built))), fuzz $(mmss $((SECONDS - tested))))")
  return $rc
}

for s in $stages; do
  case "$s" in
    release) release_stage || failed=1 ;;
    sanitizers) sanitizers_stage || failed=1 ;;
    *) echo "run-tests.sh: unknown stage '$s' (QIWARP_CI_STAGES: release sanitizers)" >&2; exit 2 ;;
  esac
done
for l in "${summary[@]}"; do echo "run-tests: $l"; done
verdict=PASS
[ "$failed" = 0 ] || verdict=FAIL
echo "run-tests: $verdict in $(mmss $((SECONDS - start)))"
exit "$failed"
