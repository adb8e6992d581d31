#!/usr/bin/env bash
# Boots the fetched Debian kernel with an initramfs under qemu-system-x86_64 (software emulation:
# no KVM needed), the console on stdout, bounded by a timeout. Exits with the status the guest's
# test printed (QIWARP-VM-EXIT=<n>), 124 when the timeout killed qemu, 125 when the guest never
# reported one.
# Usage: scripts/vm/boot.sh KERNEL_DIR INITRAMFS LOG [TIMEOUT_S]
set -uo pipefail
kdir=${1:?usage: boot.sh KERNEL_DIR INITRAMFS LOG [TIMEOUT_S]}
initrd=${2:?missing INITRAMFS}
log=${3:?missing LOG}
limit=${4:-480}
qemu=$(command -v qemu-system-x86_64) || { echo "boot: qemu-system-x86_64 not found (apt-get install qemu-system-x86)" >&2; exit 1; }
# Software emulation by default: a /dev/kvm that opens is no proof that KVM works (on this CI's
# machines a nested /dev/kvm is writable, yet the guest hangs in SeaBIOS until the timeout).
# QIWARP_VM_ACCEL=kvm opts in where KVM is known to work.
accel=tcg,thread=multi
[ "${QIWARP_VM_ACCEL:-tcg}" = kvm ] && [ -w /dev/kvm ] && accel=kvm
cpus=$(nproc); [ "$cpus" -gt 2 ] && cpus=2
start=$(date +%s%N)
timeout --signal=KILL "$limit" "$qemu" -accel "$accel" -cpu max -smp "$cpus" -m 768 \
  -nographic -no-reboot -nodefaults -serial stdio -monitor none \
  -kernel "$kdir/vmlinuz" -initrd "$initrd" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3 rdinit=/init" </dev/null >"$log" 2>&1
rc=$?
ms=$(( ($(date +%s%N) - start) / 1000000 ))
echo "boot: qemu ran $((ms / 1000)).$(printf %03d $((ms % 1000))) s (accel $accel, $cpus cpu(s))"
if [ $rc -eq 137 ] || [ $rc -eq 124 ]; then
  echo "boot: TIMEOUT after ${limit} s; the console log ends with:" >&2
  tail -n 30 "$log" >&2
  exit 124
fi
status=$(tr -d '\r' <"$log" | sed -n 's/^QIWARP-VM-EXIT=\([0-9]*\)$/\1/p' | tail -n1)
if [ -z "$status" ]; then
  echo "boot: the guest did not report a result (qemu exit $rc); console log:" >&2
  tail -n 40 "$log" >&2
  exit 125
fi
exit "$status"
