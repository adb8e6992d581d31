#!/usr/bin/python3
"""rt-warp against a Python cv2 script, end to end, as whole processes (issue #13 part 2).

Usage: run.py RT_WARP [--runs N] [--dir DIR] [--kernels a,b] [--formats jpg,png]

Makes the inputs once (make_inputs.py: a 12 MP photo as JPEG and PNG, a 4000x3000 calibration),
then for every kernel and format runs, alternately, N times each:
  rt-warp --quiet --kernel K --undistort cal.yml photo.EXT out.EXT
  /usr/bin/python3 cv2_undistort.py cal.yml photo.EXT cv2.EXT    (imread, initUndistortRectifyMap,
                                                                 remap INTER_CUBIC, imwrite)
each under /usr/bin/time -v (wall time, maximum RSS). Interpreter start and imports count for the
script, as they do for a user's. Prints a Markdown table: medians, and the median of the per-pair
ratios rt-warp / cv2 (pairs run back to back, so a shared machine's load hits both alike).
"""
import argparse
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def timed(cmd):
    r = subprocess.run(["/usr/bin/time", "-v", *cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", r.stderr)
    wall = int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr).group(1)) / 1024.0
    return wall, rss


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rt_warp")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--dir", default="/tmp/rt_warp_vs_cv2")
    ap.add_argument("--kernels", default="sacht-cubic,sacht-quadratic")
    ap.add_argument("--formats", default="jpg,png")
    a = ap.parse_args()
    d = a.dir
    if not all(os.path.exists(os.path.join(d, f)) for f in ("photo.jpg", "photo.png", "cal.yml")):
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "make_inputs.py"), d], check=True)
    w, h, c = 4000, 3000, 3
    image_mb = w * h * c / 2**20
    map_mb = 6.0 * w * h / 2**20  # the engine's static map, ~6 B/px (docs/engine.md)
    bound = 4 * (2 * image_mb) + map_mb
    nproc = os.cpu_count()
    load = open("/proc/loadavg").read().split()[:3]
    print("machine: %d cores, load average at start %s; %d alternating runs per case" % (nproc, " ".join(load), a.runs))
    print("RSS bound (issue #13): 4 x (input + output %.0f MB) + map %.0f MB = %.0f MB\n" % (2 * image_mb, map_mb, bound))
    print("| kernel | format | rt-warp wall (median) | cv2 script wall (median) | ratio (median of pairs) | rt-warp RSS | cv2 RSS |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    ok = True
    for kernel in a.kernels.split(","):
        for ext in a.formats.split(","):
            src = os.path.join(d, "photo." + ext)
            ours_cmd = [a.rt_warp, "--quiet", "--overwrite", "--kernel", kernel, "--undistort", os.path.join(d, "cal.yml"), src,
                        os.path.join(d, "out." + ext)]
            cv2_cmd = ["/usr/bin/python3", os.path.join(HERE, "cv2_undistort.py"), os.path.join(d, "cal.yml"), src,
                       os.path.join(d, "cv2." + ext)]
            timed(ours_cmd), timed(cv2_cmd)  # warm the page cache, untimed
            ours, theirs, ratios = [], [], []
            for i in range(a.runs):
                pair = (timed(ours_cmd), timed(cv2_cmd)) if i % 2 == 0 else tuple(reversed((timed(cv2_cmd), timed(ours_cmd))))
                ours.append(pair[0])
                theirs.append(pair[1])
                ratios.append(pair[0][0] / pair[1][0])
            r = statistics.median(ratios)
            rss = max(x[1] for x in ours)
            ok = ok and r <= 1.0 and rss <= bound
            print("| %s | %s | %.2f s | %.2f s | **%.2f** | %.0f MB | %.0f MB |" % (
                kernel, ext, statistics.median(x[0] for x in ours), statistics.median(x[0] for x in theirs), r,
                rss, max(x[1] for x in theirs)))
            sys.stdout.flush()
    print("\ntarget (ratio <= 1.0, RSS <= %.0f MB): %s" % (bound, "met" if ok else "MISSED"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
