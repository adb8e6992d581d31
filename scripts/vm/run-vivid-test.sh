#!/usr/bin/env bash
# The vm test: fetches Debian's kernel (apt-get download, once, into WORK), builds an initramfs with
# vivid's modules and the test executable, boots it under qemu and reports the guest's test output.
# Usage: scripts/vm/run-vivid-test.sh WORK EXECUTABLE [ARG...] [-- FILE...]
#   WORK        build-tree directory for the kernel, the initramfs and the console log
#   ARG...      arguments of the executable
#   FILE...     files the executable reads (copied to its working directory /data; an executable
#               among them, e.g. rt-camera, brings its shared libraries)
# Environment: QIWARP_VM_TIMEOUT (seconds qemu may run, default 480: a hang, not a slow host; a run took 240 s at a host load of 18).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=${1:?usage: run-vivid-test.sh WORK EXECUTABLE [ARG...] [-- FILE...]}
exe=${2:?missing EXECUTABLE}
shift 2
args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do args+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
mkdir -p "$work"
t0=$(date +%s%N)
stamp() { local ms=$(( ($(date +%s%N) - t0) / 1000000 )); printf '[%d.%03d s] ' $((ms / 1000)) $((ms % 1000)); }

stamp; echo "fetching the kernel (apt-get download linux-image-amd64, cached in $work/kernel)"
bash "$here/fetch-kernel.sh" "$work/kernel"
stamp; echo "kernel $(cat "$work/kernel/version")"
bash "$here/build-initramfs.sh" "$work/kernel" "$work/initramfs.cpio.gz" "$exe" "${args[@]}" -- "$@" \
  | sed "s/^/$(stamp)/"
stamp; echo "booting under qemu-system-x86_64 (console: $work/console.log)"
set +e
bash "$here/boot.sh" "$work/kernel" "$work/initramfs.cpio.gz" "$work/console.log" "${QIWARP_VM_TIMEOUT:-480}"
rc=$?
set -e
# The guest's own output (test results), without kernel noise.
tr -d '\r' <"$work/console.log" | grep -v '^\[ *[0-9]*\.[0-9]*\]' | sed 's/^/  guest| /'
stamp; echo "vm test exit status $rc"
exit $rc
