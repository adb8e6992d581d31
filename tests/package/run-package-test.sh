#!/usr/bin/env bash
# The package test (ctest -L package): installs the build tree into a fresh temporary prefix and
# uses it as a user would, with LD_LIBRARY_PATH unset throughout:
#  1. the installed layout: headers as in the tree, the generated kernel header, data, docs, the
#     CMake package, qiwarp.pc, shared libraries with their SONAME;
#  2. every installed ELF file that needs a qiwarp library has a RUNPATH starting with $ORIGIN;
#     the tools run (--help, a tiny real warp), and so do the GStreamer plugin (gst-inspect, a
#     pipeline) and the Python module (a remap) when installed, also after the prefix has moved;
#  3. tests/package/consumer built with find_package(qiwarp CONFIG) and run;
#  4. resample_consumer.cpp built with `pkg-config --cflags --libs qiwarp` and run;
#  5. the consumer built with add_subdirectory(<source tree>) (static core only) and run.
# Usage: run-package-test.sh BUILD SOURCE CMAKE GENERATOR MAKE_PROGRAM CXX LIBDIR SHARED
#                            "COMPONENTS" "TOOLS" [LAUNCHER]
# QIWARP_PACKAGE_GST_DIR / QIWARP_PACKAGE_PYTHON_DIR (relative to the prefix) and
# QIWARP_PACKAGE_PYTHON (the interpreter) name the installed plugin and module, when built.
# QIWARP_PACKAGE_TEST_KEEP=1 keeps the temporary folder (prefix, consumer builds, logs) for a look.
set -euo pipefail
[ -n "${QIWARP_PACKAGE_TEST_KEEP:-}" ] && keep=1 || keep=
build=$1 src=$2 cmake=$3 generator=$4 make_program=$5 cxx=$6 libdir=$7 shared=$8
components=$9 tools=${10} launcher=${11:-}
unset LD_LIBRARY_PATH
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/qiwarp-package.XXXXXX")
[ -n "$keep" ] && echo "keeping $tmp" || trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
t0=$(date +%s)
step() { echo "== [$(( $(date +%s) - t0 )) s] $*"; }
fail() { echo "package test: FAILED: $*" >&2; exit 1; }
gen_args=(-G "$generator" -DCMAKE_MAKE_PROGRAM="$make_program" -DCMAKE_CXX_COMPILER="$cxx"
          -DCMAKE_BUILD_TYPE=Release)
[ -n "$launcher" ] && gen_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")

step "cmake --install $build --prefix $prefix"
"$cmake" --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }

step "installed layout"
for f in include/rt_resample/engine/resampler.h include/rt_resample/kernels.h include/rt_resample/image.h \
         include/qiwarp/generated/qi_kernels.h share/qiwarp/qi_kernels.json share/doc/qiwarp/README.md \
         share/doc/qiwarp/install.md "$libdir/cmake/qiwarp/qiwarpConfig.cmake" \
         "$libdir/cmake/qiwarp/qiwarpConfigVersion.cmake" "$libdir/pkgconfig/qiwarp.pc"; do
  [ -f "$prefix/$f" ] || fail "$f is not installed"
done
case " $components " in *" rt_platform "*)
  for f in include/platform/warp_processor.h share/qiwarp/synthetic-1280x720.yml; do
    [ -f "$prefix/$f" ] || fail "$f is not installed"
  done ;;
esac
for c in $components; do
  if [ "$shared" = ON ]; then
    so=$prefix/$libdir/libqiwarp_$c.so.0
    [ -f "$so" ] || fail "$so is not installed"
    readelf -d "$so" | grep -q "SONAME.*\[libqiwarp_$c.so.0\]" || fail "$so has no SONAME libqiwarp_$c.so.0"
  else
    [ -f "$prefix/$libdir/libqiwarp_$c.a" ] || fail "libqiwarp_$c.a is not installed"
  fi
done

# Two shared libraries defining the same strong symbol link without complaint (one silently
# interposes the other, unlike static libraries, where the linker refuses): none may.
if [ "$shared" = ON ]; then
  step "no strong symbol exported by two qiwarp libraries"
  for c in $components; do
    nm -D --defined-only "$prefix/$libdir/libqiwarp_$c.so.0" | awk -v lib="$c" '$2 ~ /^[TDBRG]$/ {print $3, lib}'
  done | grep -Ev '^(_end|_edata|__bss_start) '`# the linker's own, in every object` | sort >"$tmp/symbols.txt"
  dups=$(awk '{n[$1]++; l[$1] = l[$1] " " $2} END {for (s in n) if (n[s] > 1) print s ":" l[s]}' "$tmp/symbols.txt")
  [ -z "$dups" ] || fail "symbols defined in several qiwarp libraries:
$dups"
  echo "  $(wc -l <"$tmp/symbols.txt") strong symbols, each in one library"
fi

step "RUNPATH of every installed ELF file that needs a qiwarp library"
checked=0
while IFS= read -r f; do
  head -c4 "$f" | grep -q $'\x7fELF' || continue
  dyn=$(readelf -d "$f" 2>/dev/null || true)
  grep -q 'NEEDED.*\[libqiwarp_' <<<"$dyn" || continue
  runpath=$(sed -n 's/.*(RUNPATH).*\[\(.*\)\]/\1/p' <<<"$dyn")
  case "$runpath" in
    '$ORIGIN'*) echo "  ${f#"$prefix"/}: RUNPATH $runpath"; checked=$((checked + 1)) ;;
    *) fail "${f#"$prefix"/} needs qiwarp libraries but its RUNPATH is '$runpath', not \$ORIGIN-relative" ;;
  esac
done < <(find "$prefix" -type f)
[ "$shared" = OFF ] || [ "$checked" -gt 0 ] || fail "no installed file links a qiwarp library"

# The installed tools, with LD_LIBRARY_PATH unset: --help, and rt-warp warping a small PGM by whole
# pixels, which must give its identity warp shifted (pixel centres land on pixel centres); run once per
# prefix into the same files, hence --overwrite (existing outputs are kept without it).
run_tools() {
  local p=$1
  for t in $tools; do
    [ -x "$p/bin/$t" ] || fail "bin/$t is not installed"
    "$p/bin/$t" --help >"$tmp/help.txt" 2>&1 || fail "bin/$t --help failed: $(head -c 600 "$tmp/help.txt")"
    grep -qi "usage" "$tmp/help.txt" || fail "bin/$t --help does not print a usage"
  done
  case " $tools " in *" rt-warp "*)
    python3 - "$tmp/in.pgm" <<'PY'
import math, sys
w, h = 24, 16
px = bytes(int(round(128 + 90 * math.sin(0.4 * x) * math.cos(0.3 * y))) for y in range(h) for x in range(w))
open(sys.argv[1], "wb").write(b"P5\n%d %d\n255\n" % (w, h) + px)
PY
    "$p/bin/rt-warp" --quiet --overwrite --translate 0,0 "$tmp/in.pgm" "$tmp/same.pgm" || fail "rt-warp --translate 0,0"
    "$p/bin/rt-warp" --quiet --overwrite --translate 3,2 "$tmp/in.pgm" "$tmp/moved.pgm" || fail "rt-warp --translate 3,2"
    python3 - "$tmp/same.pgm" "$tmp/moved.pgm" <<'PY' || fail "rt-warp's whole-pixel translation is not its identity output shifted"
import sys
def read(p):
    d = open(p, "rb").read()
    head = d.split(b"\n", 3)
    w, h = map(int, head[1].split())
    return w, h, head[3]
w, h, same = read(sys.argv[1])
w2, h2, moved = read(sys.argv[2])
assert (w, h) == (w2, h2) == (24, 16), (w, h, w2, h2)
bad = [(x, y) for y in range(2, h) for x in range(3, w) if moved[y * w + x] != same[(y - 2) * w + x - 3]]
print("  rt-warp --translate 3,2: %d of %d pixels differ from the shifted identity output" % (len(bad), (w - 3) * (h - 2)))
sys.exit(1 if bad else 0)
PY
    ;;
  esac
  if [ -n "${QIWARP_PACKAGE_GST_DIR:-}" ]; then
    local plugin=$p/$QIWARP_PACKAGE_GST_DIR
    [ -f "$plugin/libgstqiwarp.so" ] || fail "$QIWARP_PACKAGE_GST_DIR/libgstqiwarp.so is not installed"
    # A registry of its own: the user's is neither read nor written.
    GST_PLUGIN_PATH=$plugin GST_REGISTRY=$tmp/gst-registry.bin gst-inspect-1.0 qiwarp >"$tmp/inspect.txt" 2>&1 ||
      fail "gst-inspect-1.0 qiwarp from the prefix: $(head -c 600 "$tmp/inspect.txt")"
    grep -q "$plugin/libgstqiwarp.so" "$tmp/inspect.txt" || fail "gst-inspect-1.0 did not load the installed plugin"
    GST_PLUGIN_PATH=$plugin GST_REGISTRY=$tmp/gst-registry.bin gst-launch-1.0 -q videotestsrc num-buffers=3 ! \
      video/x-raw,format=GRAY8,width=64,height=48 ! qiwarp warp=rotate:5 ! fakesink >"$tmp/launch.txt" 2>&1 ||
      fail "a pipeline with the installed qiwarp element: $(head -c 600 "$tmp/launch.txt")"
    echo "  GStreamer: qiwarp from $plugin"
  fi
  if [ -n "${QIWARP_PACKAGE_PYTHON_DIR:-}" ]; then
    PYTHONPATH=$p/$QIWARP_PACKAGE_PYTHON_DIR PYTHONDONTWRITEBYTECODE=1 "$QIWARP_PACKAGE_PYTHON" - "$p" <<'PY' ||
import sys
import numpy as np
import qiwarp
assert qiwarp.__file__.startswith(sys.argv[1]), qiwarp.__file__
img = np.arange(48 * 64, dtype=np.float32).reshape(48, 64) % 17
yy, xx = np.mgrid[0:48, 0:64].astype(np.float32)
# A whole-pixel translation is the identity warp shifted (the kernels approximate, they need not
# interpolate: compare with the identity output), away from the borders the kernel reaches.
same = qiwarp.remap(img, xx, yy, kernel="sacht-cubic", border="clamp")
moved = qiwarp.remap(img, xx + 2, yy + 1, kernel="sacht-cubic", border="clamp")
assert np.abs(same - img).max() > 0.01, "the identity warp is not a copy (the engine ran)"
d = np.abs(moved[8:-8, 8:-8] - same[9:-7, 10:-6]).max()
assert d < 1e-3, "whole-pixel translation: %g" % d
print("  Python: qiwarp %s from %s" % (qiwarp.__version__, qiwarp.__file__))
PY
      fail "the installed Python module"
  fi
}
step "installed tools ($tools)"
run_tools "$prefix"
step "the same tools after moving the prefix (no absolute paths into it)"
mv "$prefix" "$tmp/moved-prefix"
run_tools "$tmp/moved-prefix"
mv "$tmp/moved-prefix" "$prefix"

step "consumer: find_package(qiwarp CONFIG REQUIRED COMPONENTS rt_resample $components)"
"$cmake" -S "$here/consumer" -B "$tmp/find" "${gen_args[@]}" -DCMAKE_PREFIX_PATH="$prefix" \
  "-DQIWARP_COMPONENTS=${components// /;}" >"$tmp/find.log" 2>&1 || { cat "$tmp/find.log"; fail "configure (find_package)"; }
grep "qiwarp .* from" "$tmp/find.log" || true
"$cmake" --build "$tmp/find" >"$tmp/find-build.log" 2>&1 || { cat "$tmp/find-build.log"; fail "build (find_package)"; }
"$tmp/find/resample_consumer" || fail "resample_consumer (find_package)"
if [[ " $components " == *" rt_platform "* ]]; then
  [ -x "$tmp/find/platform_consumer" ] || fail "qiwarp::rt_platform missing from the package"
  "$tmp/find/platform_consumer" || fail "platform_consumer"
fi
if [[ " $components " == *" meshfix_vol "* ]]; then
  [ -x "$tmp/find/mesh_consumer" ] || fail "qiwarp::meshfix_vol missing from the package"
  "$tmp/find/mesh_consumer" || fail "mesh_consumer"
fi

# pkg-config: a non-system prefix needs -Wl,-rpath (or LD_LIBRARY_PATH) to find the shared library
# at run time; pkg-config only tells the compiler and the linker (docs/install.md).
step "consumer: pkg-config --cflags --libs qiwarp"
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
flags=$(pkg-config --cflags --libs qiwarp) || fail "pkg-config qiwarp"
[ "$(pkg-config --modversion qiwarp)" = "$(sed -n 's/^Version: //p' "$prefix/$libdir/pkgconfig/qiwarp.pc")" ] || fail "pkg-config --modversion"
echo "  $flags"
static_flags=()
[ "$shared" = ON ] || static_flags=($(pkg-config --static --libs qiwarp))
# shellcheck disable=SC2086
"$cxx" -std=c++17 -O2 -Wall -Wextra -Werror "$here/consumer/resample_consumer.cpp" -o "$tmp/pc_consumer" \
  $flags "${static_flags[@]}" "-Wl,-rpath,$prefix/$libdir" || fail "build (pkg-config)"
"$tmp/pc_consumer" || fail "resample_consumer (pkg-config)"
if [ "$shared" = ON ]; then
  loaded=$(ldd "$tmp/pc_consumer" | grep libqiwarp_rt_resample || true)
  echo "  $loaded"
  [[ "$loaded" == *"=> $prefix/"* ]] || fail "pc_consumer does not load the installed library"
fi

step "consumer: add_subdirectory($src) (rt_resample only, static)"
s0=$(date +%s)
"$cmake" -S "$here/consumer" -B "$tmp/subdir" "${gen_args[@]}" -DQIWARP_SOURCE_DIR="$src" \
  >"$tmp/subdir.log" 2>&1 || { cat "$tmp/subdir.log"; fail "configure (add_subdirectory)"; }
"$cmake" --build "$tmp/subdir" >"$tmp/subdir-build.log" 2>&1 || { tail -50 "$tmp/subdir-build.log"; fail "build (add_subdirectory)"; }
echo "  configured and built in $(( $(date +%s) - s0 )) s"
[ ! -e "$tmp/subdir/platform_consumer" ] || fail "add_subdirectory with QIWARP_BUILD_PLATFORM=OFF built the platform"
"$tmp/subdir/resample_consumer" || fail "resample_consumer (add_subdirectory)"
ldd "$tmp/subdir/resample_consumer" | grep -q libqiwarp && fail "the add_subdirectory consumer links a shared qiwarp library"
step "package test: OK"
