#!/usr/bin/env python3
"""qiwarp beside OpenCV's cameraundistort (gstreamer1.0-opencv) in gst-launch-1.0 pipelines.

Every run is
    taskset -c CORES gst-launch-1.0 -q videotestsrc num-buffers=N pattern=ball \
        ! video/x-raw,format=RGB,width=1920,height=1080,framerate=30/1 ! X ! fakesink sync=false
for X = identity (the source alone), qiwarp (sacht-quadratic, threads=2) and cameraundistort (the
same calibration in its settings string; bilinear remap, the only interpolation it has). Both take
RGB natively, so no videoconvert is involved. pattern=ball moves every frame (nothing to cache) and
is cheap to draw.

Per-frame cost of a pipeline = (t(N) - t(n0)) / (N - n0) from two runs of different lengths: process
start, plugin loading and each element's one-off map preparation cancel out. The element's cost is
that minus the source's (identity) per-frame cost, from the same round. Rounds alternate the order
of the three pipelines; the medians over rounds are printed. Wall time is what a live pipeline
feels; CPU time (user + sys of gst-launch, all its threads) is printed beside it because the
machine may be shared.

    python3 bench/gstreamer/bench.py --plugin-dir build/release/gstreamer-1.0
"""
import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CALIB = os.path.join(HERE, "cam-1920x1080.yml")


def matrix(text, name):
    """The data of an OpenCV FileStorage YAML matrix `name` as a list of numbers."""
    m = re.search(name + r":\s*!!opencv-matrix.*?data:\s*\[([^\]]*)\]", text, re.S)
    if not m:
        sys.exit(f"{CALIB}: no {name} matrix")
    return [float(v) for v in m.group(1).replace("\n", " ").split(",")]


def undistort_settings(path):
    """cameraundistort's `settings`: cameraMatrix and distCoeffs as OpenCV FileStorage XML (what
    the element's camera_deserialize_undistort_settings reads), quoted for gst-launch."""
    text = open(path).read()
    k = matrix(text, "camera_matrix")
    d = matrix(text, "distortion_coefficients")

    def mat(name, rows, cols, data):
        return (f'<{name} type_id="opencv-matrix"><rows>{rows}</rows><cols>{cols}</cols><dt>d</dt>'
                f'<data>{" ".join(repr(v) for v in data)}</data></{name}>')

    xml = ('<?xml version="1.0"?><opencv_storage>' + mat("cameraMatrix", 3, 3, k) +
           mat("distCoeffs", 1, len(d), d) + "</opencv_storage>")
    return 'settings="' + xml.replace('"', '\\"') + '"'


def run(cores, frames, element, env):
    """Wall and CPU seconds of one gst-launch-1.0 run."""
    cmd = ["taskset", "-c", cores, "gst-launch-1.0", "-q", "videotestsrc", f"num-buffers={frames}",
           "pattern=ball", "!", "video/x-raw,format=RGB,width=1920,height=1080,framerate=30/1", "!",
           *element, "!", "fakesink", "sync=false"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0 or "ERROR" in r.stdout or "WARNING" in r.stdout:
        sys.exit(f"failed: {' '.join(cmd)}\n{r.stdout}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--plugin-dir", default=os.path.join(HERE, "..", "..", "build", "release", "gstreamer-1.0"),
                    help="folder of libgstqiwarp.so [build/release/gstreamer-1.0]")
    ap.add_argument("--frames", type=int, default=300, help="frames of the long run [300]")
    ap.add_argument("--short", type=int, default=30, help="frames of the short run [30]")
    ap.add_argument("--rounds", type=int, default=5, help="alternating rounds [5]")
    ap.add_argument("--cores", default="0,1", help="taskset -c list [0,1]")
    ap.add_argument("--threads", type=int, default=2, help="qiwarp threads [2]")
    ap.add_argument("--kernel", default="sacht-quadratic", help="qiwarp kernel [sacht-quadratic]")
    a = ap.parse_args()
    if not os.path.exists(os.path.join(a.plugin_dir, "libgstqiwarp.so")):
        sys.exit(f"no libgstqiwarp.so in {a.plugin_dir} (build the gstqiwarp target, or give --plugin-dir)")

    env = dict(os.environ)
    env["GST_PLUGIN_PATH"] = os.path.abspath(a.plugin_dir)
    registry = tempfile.NamedTemporaryFile(prefix="qiwarp-bench-registry-", suffix=".bin", delete=False)
    registry.close()
    env["GST_REGISTRY"] = registry.name  # not the user's registry
    cases = {
        "identity": ["identity"],
        "qiwarp": ["qiwarp", f"calib={CALIB}", f"kernel={a.kernel}", f"threads={a.threads}"],
        "cameraundistort": ["cameraundistort", undistort_settings(CALIB)],
    }
    try:
        for element in cases.values():  # warm-up: registry, page cache
            run(a.cores, a.short, element, env)
        per_frame = {name: {"wall": [], "cpu": []} for name in cases}
        names = list(cases)
        for r in range(a.rounds):
            order = names if r % 2 == 0 else names[::-1]
            for name in order:
                wl, cl = run(a.cores, a.frames, cases[name], env)
                ws, cs = run(a.cores, a.short, cases[name], env)
                per_frame[name]["wall"].append((wl - ws) / (a.frames - a.short) * 1e3)
                per_frame[name]["cpu"].append((cl - cs) / (a.frames - a.short) * 1e3)
            print(f"round {r + 1}: " + ", ".join(
                f"{n} {per_frame[n]['wall'][-1]:.2f} ms" for n in names), file=sys.stderr)
    finally:
        os.unlink(registry.name)

    def over_source(name, kind):
        return statistics.median(x - s for x, s in zip(per_frame[name][kind], per_frame["identity"][kind]))

    print(f"RGB 1920x1080, taskset -c {a.cores}, {a.rounds} rounds of {a.frames} - {a.short} frames, medians")
    print(f"{'pipeline':<16} {'wall ms/frame':>14} {'over source':>12} {'CPU ms/frame':>13} {'over source':>12}")
    for name in names:
        w = statistics.median(per_frame[name]["wall"])
        c = statistics.median(per_frame[name]["cpu"])
        ow = "" if name == "identity" else f"{over_source(name, 'wall'):.2f}"
        oc = "" if name == "identity" else f"{over_source(name, 'cpu'):.2f}"
        print(f"{name:<16} {w:>14.2f} {ow:>12} {c:>13.2f} {oc:>12}")
    rw = over_source("qiwarp", "wall") / over_source("cameraundistort", "wall")
    rc = over_source("qiwarp", "cpu") / over_source("cameraundistort", "cpu")
    print(f"qiwarp / cameraundistort over the source: wall {rw:.2f}x, CPU {rc:.2f}x (target <= 0.5x wall)")


if __name__ == "__main__":
    main()
