#!/usr/bin/env python3
"""Markdown tables of an `rt-bench --json` run, as bench/README.md shows them.

    python3 bench/speed/tables.py bench/speed/results-epyc-avx512.jsonl

Prints: the OpenCV peers per map and format, the undistortion table on the widest target, the
per-target table (ms / ratio to the alternated peer), and the rotation table; for a run with
--threads N, the wall time against one thread's (timed alternately in the same run). The allowed
ratios are the run's own (`target_ratio`: rt-bench's targets when it ran).
"""
import json
import sys

KERNELS = ["sacht-linear", "sacht-quadratic", "sacht-cubic"]
ALL_FORMATS = ["gray8", "rgb24", "bgr24", "rgba32", "yuyv", "nv12", "i420", "gray16"]


def load(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def pick(rows, **kw):
    return [r for r in rows if all(r.get(k) == v for k, v in kw.items())]


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: tables.py RESULTS.jsonl")
    rows = load(sys.argv[1])
    formats = [f for f in ALL_FORMATS if pick(rows, format=f)]
    targets = [t for t in ["AVX3", "AVX2", "SSE4", "SVE2", "SVE", "NEON"] if pick(rows, target=t)]
    if not targets:
        sys.exit("tables.py: no rows with a known target in " + sys.argv[1])
    best = targets[0]

    print("OpenCV 4.6 remap in the same run (ms, linear / cubic / lanczos4):")
    for m in ["undistort", "rotate7"]:
        for f in formats:
            r = pick(rows, map=m, format=f, target=best)
            if r and "opencv_linear_ms_median" in r[0]:
                r = r[0]
                print(f"- {m} {f}: {r['opencv_linear_ms_median']:.2f} / {r['opencv_cubic_ms_median']:.2f} / "
                      f"{r['opencv_lanczos4_ms_median']:.2f}")
    print()

    def cases(of, m, field):
        """(arithmetic, format, kernel, row) of map m on the widest target, rows having `field`."""
        for a in ["float", "fixed"]:
            for f in formats:
                for k in KERNELS:
                    r = pick(of, map=m, format=f, kernel=k, arithmetic=a, target=best)
                    if r and field in r[0]:
                        yield a, f, k, r[0]

    def main_table(m):
        print("| format | kernel | arithmetic | ms | prefilter | gather | Mpix/s | OpenCV peer (alternated) | ratio | target | |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for a, f, k, r in cases(rows, m, "ratio"):
            peer = r["target_peer"].replace("opencv_", "")
            ratio = r["ratio"]
            bold = f"**{ratio:.2f}**" if a == "float" else f"{ratio:.2f}"
            print(f"| {f} | {k} | {a} | {r['ms_median']:.2f} | {r['prefilter_ms_median']:.2f} | "
                  f"{r['gather_ms_median']:.2f} | {r['mpix_per_s']:.0f} | {peer} "
                  f"{r['target_peer_ms_median_alternated']:.2f} | {bold} | ≤ {r['target_ratio']:.2f} | "
                  f"{'met' if r['meets_target'] else 'missed'} |")

    print(f"Undistortion map (the targets' case), {best}:\n")
    main_table("undistort")
    print()
    print("Per target (undistortion map; ms / ratio to the alternated peer):\n")
    print("| format | kernel | arithmetic | " + " | ".join(targets) + " |")
    print("| --- | --- | --- | " + " | ".join("---" for _ in targets) + " |")
    for a in ["float", "fixed"]:
        for f in formats:
            for k in KERNELS:
                cells = []
                for t in targets:
                    r = pick(rows, map="undistort", format=f, kernel=k, arithmetic=a, target=t)
                    cells.append(f"{r[0]['ms_median']:.2f} / {r[0]['ratio']:.2f}" if r and "ratio" in r[0] else "")
                print(f"| {f} | {k} | {a} | " + " | ".join(cells) + " |")
    print()
    print(f"Rotation (7°), {best}:\n")
    main_table("rotate7")
    print()
    mem = sorted({(r["target"], round(r["map_bytes_per_pixel"], 2)) for r in pick(rows, map="undistort")})
    print("Map bytes per output pixel: " + ", ".join(f"{t} {b}" for t, b in mem))
    threaded = [r for r in rows if "speedup_vs_1_thread" in r]
    if threaded:
        print()
        print(f"Threads ({threaded[0]['threads']}, wall time, alternated with one thread in the same run), {best}:\n")
        print("| map | format | kernel | arithmetic | 1 thread ms | threads ms | ratio | speedup | target | | bit-identical |")
        print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for m in ["undistort", "rotate7"]:
            for a, f, k, r in cases(threaded, m, "speedup_vs_1_thread"):
                one, many = r["one_thread_wall_ms_median_alternated"], r["threads_wall_ms_median_alternated"]
                print(f"| {m} | {f} | {k} | {a} | {one:.2f} | {many:.2f} | {many / one:.2f} | "
                      f"{r['speedup_vs_1_thread']:.2f} | ≤ {r['threads_target_ratio']:.1f} | "
                      f"{'met' if r['meets_threads_target'] else 'missed'} | "
                      f"{'yes' if r['bit_identical_to_1_thread'] else 'NO'} |")


if __name__ == "__main__":
    main()
