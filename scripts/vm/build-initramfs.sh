#!/usr/bin/env bash
# Builds the initramfs the vm test boots: busybox (static), the V4L2/vivid kernel modules of the
# fetched Debian kernel, the test executable with the shared libraries it needs (found with ldd;
# Debian ships libhwy only as a shared library, so the executable cannot be fully static) and the
# files it reads. /init loads the modules, runs the executable and powers off, printing
#   QIWARP-VM-EXIT=<status>
# on the console.
# Usage: scripts/vm/build-initramfs.sh KERNEL_DIR OUT.cpio.gz EXECUTABLE [ARGS...] [-- FILE...]
#   KERNEL_DIR  what fetch-kernel.sh made (modules/ and version)
#   FILE...     extra files copied to /data/ in the image (e.g. a calibration; an executable
#               brings its shared libraries)
set -euo pipefail
kdir=${1:?usage: build-initramfs.sh KERNEL_DIR OUT.cpio.gz EXECUTABLE [ARGS...] [-- FILE...]}
out=${2:?missing OUT.cpio.gz}
exe=${3:?missing EXECUTABLE}
shift 3
args=()
files=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then shift; files=("$@"); break; fi
  args+=("$1"); shift
done

busybox=$(command -v busybox || true)
[ -n "$busybox" ] || { echo "build-initramfs: busybox not found (apt-get install busybox-static)" >&2; exit 1; }
if ldd "$busybox" >/dev/null 2>&1; then
  echo "build-initramfs: $busybox is not static (install busybox-static)" >&2; exit 1
fi
command -v cpio >/dev/null || { echo "build-initramfs: cpio not found" >&2; exit 1; }
[ -x "$exe" ] || { echo "build-initramfs: $exe is not an executable" >&2; exit 1; }

root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
mkdir -p "$root"/{bin,dev,proc,sys,tmp,modules,data}
cp "$busybox" "$root/bin/busybox"

# The media stack vivid needs, in load order (modules.dep is not shipped in the .deb).
mods=(rc-core cec mc videodev videobuf2-common videobuf2-v4l2 videobuf2-memops videobuf2-vmalloc
      videobuf2-dma-contig v4l2-dv-timings v4l2-tpg vivid)
for m in "${mods[@]}"; do
  f=$(find -L "$kdir/modules/kernel" -name "$m.ko" -o -name "$m.ko.xz" | head -n1)
  [ -n "$f" ] || { echo "build-initramfs: module $m not found under $kdir/modules" >&2; exit 1; }
  case "$f" in
    *.xz) xz -dc "$f" > "$root/modules/$m.ko" ;;
    *) cp "$f" "$root/modules/$m.ko" ;;
  esac
done

# The executable and its shared libraries: the system's at their own paths (the loader finds them
# there), the build tree's (qiwarp's own shared libraries) in /lib/qiwarp, which the guest puts on
# LD_LIBRARY_PATH. Not at their build-tree paths: a build under /tmp would be hidden by the tmpfs
# the guest mounts there.
mkdir -p "$root/lib/qiwarp"
copy_libraries() {  # (a static executable has none: ldd fails, nothing to copy)
  { ldd "$1" 2>/dev/null || true; } | awk '/=> \//{print $3} /^[ \t]*\//{print $1}' | sort -u | while read -r lib; do
    case "$lib" in
      /lib/*|/lib64/*|/usr/lib/*|/usr/lib64/*)
        mkdir -p "$root$(dirname "$lib")"
        cp -L "$lib" "$root$lib" ;;
      *) cp -L "$lib" "$root/lib/qiwarp/$(basename "$lib")" ;;
    esac
  done
}
cp "$exe" "$root/bin/test"
copy_libraries "$exe"
# An executable among the files (e.g. rt-camera, which the test runs as a user would) brings its
# shared libraries too.
for f in "${files[@]}"; do
  cp "$f" "$root/data/"
  if [ -x "$f" ] && head -c 4 "$f" | grep -q ELF; then copy_libraries "$f"; fi
done

{
  echo '#!/bin/busybox sh'
  echo '/bin/busybox --install -s /bin'
  echo 'export PATH=/bin LD_LIBRARY_PATH=/lib/qiwarp'
  echo 'mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev; mount -t tmpfs tmp /tmp'
  echo 'echo "qiwarp-vm: kernel $(uname -r), $(grep -c ^processor /proc/cpuinfo) cpu(s), up $(cut -d" " -f1 /proc/uptime) s"'
  echo 'for m in '"${mods[*]}"'; do'
  echo '  opts=""; [ "$m" = vivid ] && opts="$VIVID_OPTS"'
  echo '  insmod /modules/$m.ko $opts || { echo "qiwarp-vm: insmod $m failed"; echo QIWARP-VM-EXIT=125; poweroff -f; }'
  echo 'done'
  echo 'i=0; while [ ! -e /dev/video0 ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i+1)); done'
  echo 'echo "qiwarp-vm: modules loaded, up $(cut -d" " -f1 /proc/uptime) s; devices: $(ls /dev | grep video | tr "\n" " ")"'
  echo 'cd /data'
  printf '/bin/test'
  for a in "${args[@]}"; do printf " '%s'" "$a"; done
  echo
  echo 'rc=$?'
  echo 'echo "qiwarp-vm: test finished, up $(cut -d" " -f1 /proc/uptime) s"'
  echo 'echo QIWARP-VM-EXIT=$rc'
  echo 'sync; poweroff -f'
} > "$root/init"
sed -i '2i VIVID_OPTS="n_devs=2 node_types=0x101,0x101 multiplanar=1,2"' "$root/init"
chmod +x "$root/init"

mkdir -p "$(dirname "$out")"
(cd "$root" && find . | cpio -o -H newc --quiet) | gzip -1 > "$out.tmp"
mv "$out.tmp" "$out"
echo "build-initramfs: $out ($(du -h "$out" | cut -f1))"
