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

out=build/main-job
mkdir -p "$out"
data=/usr/lib/python3/dist-packages/skimage/data   # python3-skimage's images (install-deps.sh)

step "SIMD targets of this build" "$bin/rt-warp" --simd-targets
step "rt-warp: 30 compounded 12-degree rotations of astronaut (sacht-quadratic, double reference path)" \
  "$bin/rt-warp" --reference --rotate 12 --repeat 30 --border half-symmetric --overwrite \
  "$data/astronaut.png" "$out/astronaut-rot30x12.pfm"
step "rt-quality: PSNR/SSIM of that result over the central disc" \
  "$bin/rt-quality" --compare "$data/astronaut.png" "$out/astronaut-rot30x12.pfm"
step "rt-warp: undistort camera.png with the bundled pinhole calibration" \
  "$bin/rt-warp" --undistort tests/data/calib/pinhole5_512.yml --border constant --overwrite \
  "$data/camera.png" "$out/camera-undistorted.png"
step "rt-camera: synthetic 1280x720 source, bundled undistortion, sacht-cubic, 300 frames unpaced" \
  "$bin/rt-camera" --source synthetic --size 1280x720 --kernel sacht-cubic --sink null --frames 300
mkdir -p "$out/rectified"
step "rt-camera: 5 rectified frames as PNG in $out/rectified" \
  "$bin/rt-camera" --source synthetic --size 1280x720 --kernel sacht-cubic --frames 5 \
  --sink "png:$out/rectified" --overwrite --quiet
step "GStreamer: videotestsrc NV12 1280x720 ! qiwarp (bundled undistortion, sacht-quadratic) ! fakesink, 120 frames" \
  env GST_PLUGIN_PATH=build/release/gstreamer-1.0 GST_REGISTRY="$out/gst-registry.bin" \
  gst-launch-1.0 -q videotestsrc num-buffers=120 pattern=ball ! video/x-raw,format=NV12,width=1280,height=720 ! \
  qiwarp ! fakesink
step "Python: qiwarp.undistort_rectify_map + qiwarp.remap of astronaut (numpy in, numpy out)" \
  env PYTHONPATH=build/release/python /usr/bin/python3 - "$data/astronaut.png" <<'PY'
import sys, time
import numpy as np, qiwarp
from skimage import io
img = io.imread(sys.argv[1])
h, w = img.shape[:2]
K = np.array([[0.9 * w, 0, (w - 1) / 2], [0, 0.9 * w, (h - 1) / 2], [0, 0, 1]])
mx, my = qiwarp.undistort_rectify_map(K, [-0.2, 0.05, 0, 0, 0], (w, h))
r = qiwarp.Resampler("sacht-quadratic", img.shape, img.dtype, mx, my, border="constant")
out = np.empty_like(img)
t0 = time.perf_counter(); r.process(img, out=out); ms = 1e3 * (time.perf_counter() - t0)
print("qiwarp %s: %s %s %dx%d undistorted in %.1f ms (%s)" % (qiwarp.__version__, img.dtype, img.shape, w, h, ms, r))
PY
step "meshfix-vol: tet mesh inside the bundled self-intersecting coil" \
  "$bin/meshfix-vol" tests/data/meshes/coil_small.obj -o "$out/coil.mesh" --report "$out/coil.json" --overwrite
echo "report ($out/coil.json):"
cat "$out/coil.json"
echo
step "meshfix-vol --check: the output against the input, independently" \
  "$bin/meshfix-vol" --check "$out/coil.mesh" --against tests/data/meshes/coil_small.obj
echo
echo "outputs in $out/"
