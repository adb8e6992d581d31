#!/usr/bin/env bash
# Runs the libFuzzer targets fuzz_* of the `fuzz` preset (docs/fuzzing.md).
#
#   scripts/fuzz.sh SECONDS [--build DIR] [--jobs N] [--only REGEX] [--no-build]
#       Configures (cmake --preset fuzz -B DIR) and builds every fuzz_* target in DIR (default
#       build/fuzz) when needed (--no-build: runs what DIR/bin holds), then runs each for SECONDS of wall time over a working copy of its
#       corpus (DIR/fuzz-work/<parser>/; tests/fuzz/corpus is only read), N targets at a time
#       (default 1), with -rss_limit_mb=2048 -timeout=10; crash inputs go to
#       DIR/fuzz-artifacts/<parser>/. One line per target: executions, coverage, result. Exit 1
#       naming the crashing inputs when a target fails, 0 otherwise. --only keeps the targets whose
#       parser name matches the (extended) REGEX.
#
#   scripts/fuzz.sh --cpu-minutes M [--build DIR] [--jobs N] [--only REGEX] [--chunk SECONDS]
#                   [--wait-new MINUTES]
#       The long campaign: runs every target in chunks (default 300 s of wall time each; a
#       target's last chunk only as long as the CPU time it still needs, + 15 s) until it
#       has used at least M CPU-minutes (user + system time of the fuzzer process, measured with
#       the shell's `times`: the campaign runs under `nice -n 19` on a busy machine, where wall time
#       says little). Never builds: between chunks it re-scans DIR/bin for fuzz_* binaries, so
#       targets built into DIR later (rebuild DIR with cmake --build while it runs) join, and a
#       rebuilt binary (the executable or a shared library of DIR it loads: the parsers are in
#       those) is picked up at its next chunk (each chunk runs a copy of the binary, so a
#       rebuild never changes a running one; a chunk waits while a binary or a shared
#       library in DIR is less than a minute old: the linker may still be writing it). A target whose chunk crashed waits for a new binary
#       (the crash is recorded once, not found again and again). When every target has its
#       minutes, it keeps re-scanning for new targets for --wait-new minutes (default 0) and ends.
#       State per target in DIR/fuzz-campaign/<parser>/: cpu_seconds (all chunks),
#       cpu_seconds_binary (chunks of the current binary), execs, crashes, last result, the working
#       corpus and each chunk's log. Exit 1 when a crash was found, else 0.
#
#       The harnesses' own output is discarded (-close_fd_mask=3: the parsers' messages would fill
#       the logs); libFuzzer's lines and the sanitizers' reports stay. To see a crash in full, run
#       the binary on the input: DIR/bin/fuzz_<parser> CRASH_FILE. Stop a campaign started with
#       setsid (its own process group) with: kill -- -$(cat DIR/fuzz-campaign/running)
#
#   scripts/fuzz.sh --campaign-status [--build DIR]
#       Prints the campaign's state as a markdown table (docs/fuzzing.md keeps a copy).
#
# Examples:
#   scripts/fuzz.sh 20 --jobs 2                       # CI: every target, 20 s each
#   scripts/fuzz.sh 60 --only 'calib_.*'              # the calibration readers
#   mkdir -p build/fuzz-long && setsid nohup nice -n 19 bash scripts/fuzz.sh --cpu-minutes 10 \
#       --jobs 2 --build build/fuzz-long > build/fuzz-long/campaign.log 2>&1 &
#   scripts/fuzz.sh --campaign-status --build build/fuzz-long
set -euo pipefail
# QIWARP_FUZZ_SRC: set when the campaign runs its copy of this script (below).
src=${QIWARP_FUZZ_SRC:-$(cd "$(dirname "$0")/.." && pwd)}
args=("$@")

usage() {
  sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
}

seconds="" cpu_minutes="" status=0 build="" jobs=1 only="" chunk=300 wait_new=0 no_build=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=${2:?--build needs a folder}; shift 2 ;;
    --build=*) build=${1#*=}; shift ;;
    --jobs) jobs=${2:?--jobs needs a number}; shift 2 ;;
    --jobs=*) jobs=${1#*=}; shift ;;
    --only) only=${2:?--only needs a regex}; shift 2 ;;
    --only=*) only=${1#*=}; shift ;;
    --chunk) chunk=${2:?--chunk needs seconds}; shift 2 ;;
    --chunk=*) chunk=${1#*=}; shift ;;
    --wait-new) wait_new=${2:?--wait-new needs minutes}; shift 2 ;;
    --wait-new=*) wait_new=${1#*=}; shift ;;
    --cpu-minutes) cpu_minutes=${2:?--cpu-minutes needs a number}; shift 2 ;;
    --cpu-minutes=*) cpu_minutes=${1#*=}; shift ;;
    --campaign-status) status=1; shift ;;
    --no-build) no_build=1; shift ;;
    -h|--help) usage ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; usage ;;
    *) [ -z "$seconds" ] || { echo "fuzz.sh: one SECONDS only" >&2; usage; }; seconds=$1; shift ;;
  esac
done
is_number() { [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -gt 0 ]; }
modes=$status
[ -z "$seconds" ] || modes=$((modes + 1))
[ -z "$cpu_minutes" ] || modes=$((modes + 1))
[ "$modes" -eq 1 ] || { echo "fuzz.sh: give SECONDS, --cpu-minutes M or --campaign-status" >&2; usage; }
for v in "$jobs" "$chunk"; do is_number "$v" || { echo "fuzz.sh: '$v' is not a positive integer" >&2; exit 2; }; done
[ -z "$seconds" ] || is_number "$seconds" || { echo "fuzz.sh: SECONDS '$seconds' is not a positive integer" >&2; exit 2; }
[ -z "$cpu_minutes" ] || is_number "$cpu_minutes" || { echo "fuzz.sh: --cpu-minutes '$cpu_minutes' is not a positive integer" >&2; exit 2; }
[[ "$wait_new" =~ ^[0-9]+$ ]] || { echo "fuzz.sh: --wait-new '$wait_new' is not an integer" >&2; exit 2; }

# Arithmetic on CPU seconds (fractions): awk, no bc needed.
calc() { awk "BEGIN { printf \"%.3f\", $* }"; }

build=${build:-$src/build/fuzz}
case "$build" in /*) ;; *) build=$PWD/$build ;; esac
campaign=$build/fuzz-campaign

# ---- the campaign table ------------------------------------------------------------------------
print_status() {
  [ -d "$campaign" ] || { echo "fuzz.sh: no campaign in $build (no $campaign)" >&2; exit 1; }
  local goal="?"
  [ -f "$campaign/goal_cpu_minutes" ] && goal=$(cat "$campaign/goal_cpu_minutes")
  echo "Campaign in $build (goal: $goal CPU-minutes per target), $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo
  echo "| target | CPU min (all) | CPU min (current binary) | chunks | execs | coverage | crashes | last result |"
  echo "|---|---:|---:|---:|---:|---:|---:|---|"
  local d p
  for d in "$campaign"/*/; do
    [ -f "$d/cpu_seconds" ] || continue
    p=$(basename "$d")
    printf '| fuzz_%s | %.1f | %.1f | %s | %s | %s | %s | %s |\n' "$p" \
      "$(calc "$(cat "$d/cpu_seconds") / 60")" "$(calc "$(cat "$d/cpu_seconds_binary") / 60")" \
      "$(cat "$d/chunks")" "$(cat "$d/execs")" "$(cat "$d/coverage")" "$(cat "$d/crashes")" "$(cat "$d/result")"
  done
  if [ -f "$campaign/running" ]; then echo; echo "Running (pid $(cat "$campaign/running"))."; fi
}
if [ "$status" = 1 ]; then print_status; exit 0; fi

# ---- targets -----------------------------------------------------------------------------------
# The parsers built in DIR/bin (fuzz_<parser>), filtered by --only.
list_parsers() {
  local f p
  for f in "$build"/bin/fuzz_*; do
    [ -x "$f" ] && [ -f "$f" ] || continue
    p=${f##*/fuzz_}
    if [ -n "$only" ] && ! [[ "$p" =~ ^($only)$ ]]; then continue; fi
    echo "$p"
  done
}

# Corpus folders of a parser: the seeds in the tree, then the CORPUS_EXTRA of its
# qiwarp_add_fuzz_target() (DIR/fuzz-targets/<parser>.corpus, one path a line) that exist.
corpus_paths() {
  echo "$src/tests/fuzz/corpus/$1"
  local list=$build/fuzz-targets/$1.corpus e
  [ -f "$list" ] || return 0
  while IFS= read -r e; do
    [ -n "$e" ] && [ "$e" != "$src/tests/fuzz/corpus/$1" ] && [ -e "$e" ] && echo "$e"
  done < "$list"
  return 0
}

# Fills the working corpus WORK of a parser from its corpus paths: files are copied in (without
# replacing what is there), folders are passed to libFuzzer read-only after WORK (it writes new
# inputs into the first folder only). Prints the read-only folders.
prepare_corpus() {
  local parser=$1 work=$2 p
  mkdir -p "$work"
  while IFS= read -r p; do
    if [ "$p" = "$src/tests/fuzz/corpus/$parser" ]; then
      find "$p" -type f -exec cp -n -t "$work" {} + 2>/dev/null || true
    elif [ -d "$p" ]; then
      echo "$p"
    else
      cp -n "$p" "$work/extra-$(sha1sum "$p" | cut -c1-16)-${p##*/}"
    fi
  done < <(corpus_paths "$parser")
}

# Runs one chunk: BIN for SECS wall seconds over WORK (+ read-only folders), log to LOG.
# Prints "CPU_SECONDS RC".
run_chunk() {
  local bin=$1 parser=$2 secs=$3 work=$4 log=$5 ro
  local artifacts=$build/fuzz-artifacts/$parser
  mkdir -p "$artifacts"
  mapfile -t ro < <(prepare_corpus "$parser" "$work")
  local rc=0 cpu TIMEFORMAT='%3U + %3S'
  # The shell's `time` keyword: the fuzzer's user + system CPU time, written to stderr of the
  # group (the fuzzer's own output goes to the log).
  cpu=$( { time "$bin" -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
             -close_fd_mask=3 -artifact_prefix="$artifacts/" "$work" "${ro[@]}" > "$log" 2>&1; } 2>&1 ) || rc=$?
  # The group's status is the fuzzer's.
  echo "$(calc "${cpu##*$'\n'}") $rc"
}

# From a chunk's log: executions, coverage, the crash input (or "").
log_execs() { grep -o 'stat::number_of_executed_units: [0-9]*' "$1" | tail -1 | grep -o '[0-9]*$' || echo 0; }
log_cov() { grep -o ' cov: [0-9]*' "$1" | tail -1 | grep -o '[0-9]*$' || echo 0; }
log_crash() { grep -o 'Test unit written to .*' "$1" | tail -1 | sed 's/^Test unit written to //' || true; }
log_kind() {
  grep -o -m1 'ERROR: libFuzzer: [a-z-]*\|ERROR: AddressSanitizer: [a-z-]*\|runtime error: .*\|FUZZ_CHECK failed: .*\|uncaught exception.*\|terminate called.*' "$1" | head -1 || true
}

ensure_built() {
  if [ ! -f "$build/build.ninja" ]; then
    local launcher=()
    command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    (cd "$src" && cmake --preset fuzz -B "$build" "${launcher[@]}" >/dev/null)
  fi
  grep -q '^QIWARP_FUZZ:BOOL=ON$' "$build/CMakeCache.txt" ||
    { echo "fuzz.sh: $build is not a fuzz build (QIWARP_FUZZ is off there; use cmake --preset fuzz -B DIR)" >&2; exit 1; }
  local targets
  mapfile -t targets < <(ninja -C "$build" -t targets all | sed -n 's/^\(fuzz_[A-Za-z0-9_]*\): .*/\1/p' | sort -u)
  [ ${#targets[@]} -gt 0 ] || { echo "fuzz.sh: no fuzz_* target in $build (QIWARP_FUZZ off?)" >&2; exit 1; }
  if [ -n "$only" ]; then
    local t kept=()
    for t in "${targets[@]}"; do [[ "${t#fuzz_}" =~ ^($only)$ ]] && kept+=("$t"); done
    [ ${#kept[@]} -gt 0 ] || { echo "fuzz.sh: no fuzz_* target matches --only '$only'" >&2; exit 1; }
    targets=("${kept[@]}")
  fi
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}" >/dev/null
}

# ---- SECONDS: one run per target ------------------------------------------------------------------
if [ -n "$seconds" ]; then
  [ "$no_build" = 1 ] || ensure_built
  mapfile -t parsers < <(list_parsers)
  [ ${#parsers[@]} -gt 0 ] || { echo "fuzz.sh: no fuzz_* binary in $build/bin matches" >&2; exit 1; }
  work_root=$build/fuzz-work
  mkdir -p "$work_root"
  one() {
    local p=$1 out cpu rc log=$work_root/$p.log
    out=$(run_chunk "$build/bin/fuzz_$p" "$p" "$seconds" "$work_root/$p/corpus" "$log")
    cpu=${out% *} rc=${out#* }
    local line
    line=$(printf 'fuzz_%-14s %10s execs  cov %6s  cpu %6.1f s  ' "$p" "$(log_execs "$log")" "$(log_cov "$log")" "$cpu")
    if [ "$rc" = 0 ]; then
      echo "${line}ok" > "$work_root/$p.result"
    else
      echo "${line}FAILED (exit $rc: $(log_kind "$log")) input: $(log_crash "$log"), log: $log" > "$work_root/$p.result"
    fi
    cat "$work_root/$p.result"
  }
  running=0
  for p in "${parsers[@]}"; do
    rm -f "$work_root/$p.result"
    one "$p" &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
  done
  wait || true
  failed=0
  for p in "${parsers[@]}"; do
    if ! grep -q ' ok$' "$work_root/$p.result" 2>/dev/null; then failed=$((failed + 1)); fi
  done
  if [ "$failed" -gt 0 ]; then
    echo "fuzz.sh: $failed of ${#parsers[@]} targets failed:" >&2
    for p in "${parsers[@]}"; do grep -v ' ok$' "$work_root/$p.result" >&2 2>/dev/null || echo "fuzz_$p: no result" >&2; done
    exit 1
  fi
  echo "fuzz.sh: ${#parsers[@]} targets, ${seconds} s each: no failure"
  exit 0
fi

# ---- --cpu-minutes M: the campaign --------------------------------------------------------------
goal=$((cpu_minutes * 60))
[ -d "$build/bin" ] || { echo "fuzz.sh: $build/bin does not exist: build the fuzz preset there first" >&2; exit 1; }
mkdir -p "$campaign"
# bash reads a script while it runs it: the campaign runs a copy, so that editing or updating
# scripts/fuzz.sh during the hours it runs cannot change it mid-way.
if [ -z "${QIWARP_FUZZ_SRC:-}" ]; then
  cp "$0" "$campaign/fuzz.sh"
  QIWARP_FUZZ_SRC=$src exec bash "$campaign/fuzz.sh" "${args[@]}"
fi
echo "$cpu_minutes" > "$campaign/goal_cpu_minutes"
echo $$ > "$campaign/running"
trap 'rm -f "$campaign/running"' EXIT
trap 'exit 130' INT TERM HUP

init_state() {
  local d=$campaign/$1
  [ -f "$d/cpu_seconds" ] && return 0
  mkdir -p "$d/corpus" "$d/logs"
  echo 0 > "$d/cpu_seconds"; echo 0 > "$d/cpu_seconds_binary"; echo 0 > "$d/execs"; echo 0 > "$d/crashes"
  echo 0 > "$d/chunks"; echo 0 > "$d/coverage"; echo "not run" > "$d/result"
}
# A target needs a chunk when it has less CPU time than the goal on its current binary... or, for
# one that crashed, when its binary changed since (a fix was built). "Its binary" is the
# executable and the build folder's shared libraries it loads: the parsers live in those
# libraries (libqiwarp_*.so), and a fix to one leaves the harness's executable as it was.
fingerprint() {
  local exe=$build/bin/fuzz_$1 libs
  libs=$(ldd "$exe" 2>/dev/null | awk -v b="$build/" 'index($3, b) == 1 {print $3}' | sort)
  # shellcheck disable=SC2086  # one path a line, no spaces in a build folder's library names
  cat "$exe" $libs 2>/dev/null | sha1sum | cut -c1-40
}
binary_changed() {
  local d=$campaign/$1
  if [ ! -f "$d/fingerprint" ]; then
    # State of a campaign begun before fingerprints: the executable decides, once.
    cmp -s "$build/bin/fuzz_$1" "$d/bin" || return 0
    fingerprint "$1" > "$d/fingerprint"
  fi
  [ "$(fingerprint "$1")" != "$(cat "$d/fingerprint")" ]
}
needs_chunk() {
  local d=$campaign/$1
  if [ -f "$d/waiting_for_fix" ]; then binary_changed "$1" || return 1; fi
  if binary_changed "$1"; then return 0; fi
  [ "$(calc "$(cat "$d/cpu_seconds_binary") < $goal")" = 1.000 ]
}

# True while the linker may be writing what a chunk loads: a fuzz_* binary or a shared library
# of the build folder changed within the last minute (a chunk started on a half-written file
# would crash for nothing). Compiling does not hold chunks back, linking does, briefly.
linking() {
  [ -n "$(find "$build/bin" "$build" -maxdepth 5 \( -name 'fuzz_*' -o -name '*.so*' \) -newermt '-60 seconds' \
          -not -path "$campaign/*" -print -quit 2>/dev/null)" ]
}

campaign_chunk() {
  local p=$1 d=$campaign/$1 n log out cpu rc
  while linking; do sleep 20; done
  if binary_changed "$p"; then
    cp "$build/bin/fuzz_$p" "$d/bin.new" && mv "$d/bin.new" "$d/bin"
    fingerprint "$p" > "$d/fingerprint"
    echo 0 > "$d/cpu_seconds_binary"
    rm -f "$d/waiting_for_fix"
  fi
  n=$(( $(cat "$d/chunks") + 1 ))
  log=$d/logs/chunk-$n.log
  # The last chunk of a target is cut to what it still needs (+15 s; at least 60 s): a process
  # gets at most its wall time in CPU time, so a full chunk for the last minute was wall time
  # spent past the goal (more chunks follow when a loaded machine gave it less).
  local secs need
  need=$(awk -v g="$goal" -v c="$(cat "$d/cpu_seconds_binary")" 'BEGIN { n = g - c; printf "%d", (n > 0 ? n + 15.999 : 0) }')
  secs=$chunk
  if [ ! -f "$d/waiting_for_fix" ] && [ "$need" -gt 0 ] && [ "$need" -lt "$chunk" ]; then
    secs=$(( need > 60 ? need : 60 ))
  fi
  out=$(run_chunk "$d/bin" "$p" "$secs" "$d/corpus" "$log")
  cpu=${out% *} rc=${out#* }
  echo "$n" > "$d/chunks"
  calc "$(cat "$d/cpu_seconds") + $cpu" > "$d/cpu_seconds"
  calc "$(cat "$d/cpu_seconds_binary") + $cpu" > "$d/cpu_seconds_binary"
  echo $(( $(cat "$d/execs") + $(log_execs "$log") )) > "$d/execs"
  local cov; cov=$(log_cov "$log")
  [ "$cov" -gt "$(cat "$d/coverage")" ] && echo "$cov" > "$d/coverage"
  if [ "$rc" = 0 ]; then
    echo "ok (chunk $n)" > "$d/result"
  else
    echo $(( $(cat "$d/crashes") + 1 )) > "$d/crashes"
    echo "CRASH chunk $n: $(log_kind "$log") $(log_crash "$log")" > "$d/result"
    echo "$(date -u +%FT%TZ) chunk $n: $(log_kind "$log") input $(log_crash "$log") log $log" >> "$d/crashes.txt"
    touch "$d/waiting_for_fix"
  fi
  printf '%s fuzz_%s chunk %s: cpu %.1f s, %s\n' "$(date -u +%T)" "$p" "$n" "$cpu" "$(cat "$d/result")"
}

declare -A busy=()    # parser -> pid of its running chunk
declare -A owner=()   # pid -> parser
idle_since=""
while :; do
  mapfile -t parsers < <(list_parsers)
  # Pending targets, least CPU first.
  pending=()
  for p in "${parsers[@]}"; do
    init_state "$p"
    [ -n "${busy[$p]:-}" ] && continue
    needs_chunk "$p" && pending+=("$(cat "$campaign/$p/cpu_seconds_binary") $p")
  done
  mapfile -t pending < <(printf '%s\n' "${pending[@]}" | sed '/^$/d' | sort -n | cut -d' ' -f2)
  for p in "${pending[@]}"; do
    [ "${#busy[@]}" -lt "$jobs" ] || break
    campaign_chunk "$p" &
    busy[$p]=$!
    owner[$!]=$p
  done
  if [ "${#busy[@]}" -eq 0 ]; then
    # Everything has its minutes (or waits for a fix): wait for new targets, then end.
    [ -n "$idle_since" ] || idle_since=$(date +%s)
    if [ $(( $(date +%s) - idle_since )) -ge $((wait_new * 60)) ]; then break; fi
    sleep 60
    continue
  fi
  idle_since=""
  done_pid=""
  wait -n -p done_pid "${!owner[@]}" || true
  if [ -n "$done_pid" ] && [ -n "${owner[$done_pid]:-}" ]; then
    unset "busy[${owner[$done_pid]}]"
    unset "owner[$done_pid]"
  fi
done
rm -f "$campaign/running"
print_status
crashes=0
for d in "$campaign"/*/; do [ -f "$d/crashes" ] && crashes=$((crashes + $(cat "$d/crashes"))); done
[ "$crashes" -eq 0 ]
