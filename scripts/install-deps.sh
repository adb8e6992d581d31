#!/usr/bin/env bash
# Installs every Debian 12 package the project builds, tests and benchmarks with.
# Idempotent: packages already present are not touched and nothing is printed for them.
# Usage: scripts/install-deps.sh [--no-arm64] [--with-ros]
#   --no-arm64  skip the aarch64 cross toolchain (the main job does not need it).
#   --with-ros  also ROS's calibration tools, to regenerate tests/data/calib/formats (no test needs them).
set -euo pipefail

want_arm64=1
want_ros=0
for a in "$@"; do
  case "$a" in
    --no-arm64) want_arm64=0 ;;
    --with-ros) want_ros=1 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "install-deps: unknown option '$a'" >&2; exit 2 ;;
  esac
done

if ! command -v apt-get >/dev/null 2>&1; then
  echo "install-deps: apt-get not found; this script supports Debian 12 (bookworm)" >&2
  exit 1
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null 2>&1 || { echo "install-deps: run as root or install sudo" >&2; exit 1; }
  SUDO="sudo"
fi

# Build and products.
native=(build-essential cmake ninja-build pkg-config
        libhwy-dev libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libtet1.5-dev
        libcamera-dev doctest-dev libpng-dev libturbojpeg0-dev libyuv-dev)
# Benchmarks and test-only references (OpenCV is never linked into a product).
native+=(libbenchmark-dev libopencv-dev python3-skimage)
# Into users' pipelines: the GStreamer element (and OpenCV's cameraundistort, its peer in bench/),
# the Python module (cv2 is its test-only reference).
native+=(libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev gstreamer1.0-tools
         gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-opencv
         pybind11-dev python3-dev python3-numpy python3-pytest python3-opencv)
# ROS calibration tools, only with --with-ros: no test needs them. They regenerate the committed
# test data (tests/rt_resample/reference/calib_format_files.py writes tests/data/calib/formats'
# ost.txt files with camera_calibration's writer, .ini and camera_info YAML with
# camera_calibration_parsers' convert, and checks them with its reader; cv_bridge and image_geometry
# are imported by camera_calibration).
ros=(python3-camera-calibration python3-camera-calibration-parsers python3-cv-bridge python3-image-geometry
     camera-calibration-parsers-tools)
[ "$want_ros" = 1 ] && native+=("${ros[@]}")
# Public test meshes (bull.off, elephant.off in /usr/share/doc/libcgal-dev/data.tar.gz).
native+=(libcgal-demo)
# Trust (#17): clang 14 with libFuzzer and the sanitizer runtimes (the `fuzz` preset, CI's ASan+UBSan
# and fuzz stage); assimp's test models (real and malformed models: fuzz seed corpora, mesh corpus).
native+=(clang-14 libclang-rt-14-dev assimp-testmodels)
# Real V4L2 driver test: a Debian kernel with vivid, booted under software emulation.
native+=(qemu-system-x86 busybox-static cpio kmod)
# aarch64 cross build, run under user-mode emulation.
arm64=(g++-aarch64-linux-gnu qemu-user-static libhwy-dev:arm64)

missing=()
is_installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
for p in "${native[@]}"; do is_installed "$p" || missing+=("$p"); done
if [ "$want_arm64" = 1 ]; then
  for p in "${arm64[@]}"; do is_installed "$p" || missing+=("$p"); done
fi
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
if [ "$want_arm64" = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $SUDO dpkg --add-architecture arm64
fi
log=$(mktemp)
if ! $SUDO apt-get update -qq >"$log" 2>&1; then
  cat "$log" >&2; echo "install-deps: 'apt-get update' failed (see above)" >&2; exit 1
fi
if ! DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >"$log" 2>&1; then
  tail -n 30 "$log" >&2
  echo "install-deps: 'apt-get install ${missing[*]}' failed (see above)" >&2
  exit 1
fi
rm -f "$log"
echo "install-deps: done"
