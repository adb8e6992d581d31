#!/usr/bin/env bash
# Fetches Debian's amd64 kernel (the linux-image-amd64 metapackage and the versioned image it
# depends on) with `apt-get download` into DIR and unpacks it there, once. The vm test boots that
# kernel under qemu-system-x86_64 and loads vivid, the virtual V4L2 driver it ships.
# Usage: scripts/vm/fetch-kernel.sh DIR
# Prints DIR/kernel/ layout on success: DIR/vmlinuz, DIR/modules/ (lib/modules/<version>/...),
# DIR/version. Idempotent: does nothing when DIR/version exists.
set -euo pipefail
dir=${1:?usage: fetch-kernel.sh DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
if [ -s "$dir/version" ] && [ -f "$dir/vmlinuz" ]; then exit 0; fi

cd "$dir"
rm -rf debs root && mkdir -p debs root
log=$(mktemp)
trap 'rm -f "$log"' EXIT
fail() { cat "$log" >&2; echo "fetch-kernel: $1" >&2; exit 1; }

# apt-get download runs as the invoking user; '_apt' sandboxing needs a writable dir.
(cd debs && apt-get download -q linux-image-amd64 >"$log" 2>&1) ||
  fail "'apt-get download linux-image-amd64' failed (no network or no Debian apt source?)"
meta=$(ls debs/linux-image-amd64_*.deb)
dep=$(dpkg-deb -f "$meta" Depends | tr ',' '\n' | sed -n 's/^ *\(linux-image-[0-9][^ ]*\).*/\1/p' | head -n1)
[ -n "$dep" ] || fail "cannot read the versioned kernel package from $meta"
(cd debs && apt-get download -q "$dep" >"$log" 2>&1) || fail "'apt-get download $dep' failed"
dpkg-deb -x debs/"$dep"_*.deb root || fail "cannot unpack $dep"

version=${dep#linux-image-}
[ -f "root/boot/vmlinuz-$version" ] || fail "root/boot/vmlinuz-$version missing in $dep"
ln -sf "root/boot/vmlinuz-$version" vmlinuz
ln -sfn "root/lib/modules/$version" modules
rm -rf debs
echo "$version" > version
echo "fetch-kernel: $dep unpacked in $dir"
