#!/usr/bin/python3
"""Soak of rt-camera: run it for a fixed time, sample its resident memory once a second and read
its per-second stats lines, then judge what does not depend on the machine's speed.

Inputs: the rt-camera executable, a duration, a warm-up, rt-camera's source/size/kernel/fps and an
RSS growth limit. rt-camera runs until this script sends SIGINT after --seconds (rt-camera's own
clean stop), so the run's length is wall time while its checks are not:
  - rt-camera exits 0 by itself after SIGINT (no crash, no sanitizer report, no hang: a --grace
    deadline only guards the hang) and prints its summary line;
  - it processed > 0 frames (the summary's count: how many depends on the machine, so only > 0);
  - RSS growth after warm-up <= --max-growth-kb: the largest VmRSS sampled after the warm-up minus
    the VmRSS at the end of the warm-up (a leak of any size per frame shows as growth over minutes).
Latency (rt-camera's per-second p50/p99 lines) is reported per minute, never asserted: it depends
on the machine and its load. Output: a per-minute table and a summary on stdout, optionally every
sample as CSV (--csv) and everything as JSON (--json). Exit 0 when every check holds, 1 otherwise,
2 on bad usage. No shell: rt-camera is started with subprocess and an argument list.
"""
import argparse
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import threading
import time

STATS_RE = re.compile(r"^([0-9.]+) fps, latency p50 ([0-9.]+) ms p99 ([0-9.]+) ms, dropped ([0-9]+)$")
SUMMARY_RE = re.compile(r"^rt-camera: ([0-9]+) frames in ([0-9.]+) s: ([0-9.]+) fps, latency p50 ([0-9.]+) ms "
                        r"p99 ([0-9.]+) ms, dropped ([0-9]+)")


def vm_rss_kb(pid):
    """VmRSS of PID in kB from /proc/PID/status, None once the process is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except (FileNotFoundError, ProcessLookupError):
        return None
    return None


def read_stderr(stream, start, lines, stats):
    """Collects rt-camera's stderr: every line (time-stamped) and the parsed per-second stats."""
    for raw in stream:
        line = raw.rstrip("\n")
        t = time.monotonic() - start
        lines.append(line)
        m = STATS_RE.match(line)
        if m:
            stats.append({"t": t, "fps": float(m[1]), "p50_ms": float(m[2]), "p99_ms": float(m[3]),
                          "dropped": int(m[4])})


def per_minute(stats, seconds):
    """Per-minute latency rows: mean fps and the median / max of the per-second p50 and p99."""
    rows = []
    for minute in range(max(1, int((seconds + 59) // 60))):
        win = [s for s in stats if minute * 60 <= s["t"] < (minute + 1) * 60]
        if not win:
            continue
        rows.append({"minute": minute + 1, "seconds": len(win),
                     "fps_mean": statistics.mean(s["fps"] for s in win),
                     "p50_median_ms": statistics.median(s["p50_ms"] for s in win),
                     "p99_median_ms": statistics.median(s["p99_ms"] for s in win),
                     "p99_max_ms": max(s["p99_ms"] for s in win)})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rt-camera", required=True, help="path of the rt-camera executable")
    ap.add_argument("--seconds", type=float, default=600, help="run length (default 600)")
    ap.add_argument("--warmup", type=float, default=30, help="seconds before the RSS baseline (default 30)")
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--kernel", default="sacht-cubic")
    ap.add_argument("--fps", default="30")
    ap.add_argument("--max-growth-kb", type=int, default=1024, help="RSS growth limit after warm-up (default 1024)")
    ap.add_argument("--grace", type=float, default=60, help="seconds rt-camera gets to exit after SIGINT")
    ap.add_argument("--csv", help="write every RSS sample (t_s, rss_kb) here")
    ap.add_argument("--json", help="write the samples, stats lines and verdict here")
    a = ap.parse_args()
    if a.seconds <= 0 or a.warmup < 0 or a.warmup >= a.seconds - 2:
        ap.error("wants --seconds > 0 and 0 <= --warmup < --seconds - 2")
    if not os.access(a.rt_camera, os.X_OK):
        ap.error(f"not an executable: {a.rt_camera}")

    cmd = [a.rt_camera, "--source", "synthetic", "--size", a.size, "--kernel", a.kernel, "--fps", a.fps]
    print("soak:", " ".join(cmd), f"for {a.seconds:g} s, warm-up {a.warmup:g} s", flush=True)
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, errors="replace")
    lines, stats, rss = [], [], []
    reader = threading.Thread(target=read_stderr, args=(proc.stderr, start, lines, stats), daemon=True)
    reader.start()

    # One sample a second on a fixed schedule (no drift), until the run's end or rt-camera's.
    tick = start
    while proc.poll() is None and time.monotonic() - start < a.seconds:
        kb = vm_rss_kb(proc.pid)
        if kb is not None:
            rss.append((time.monotonic() - start, kb))
        tick += 1.0
        time.sleep(max(0.0, tick - time.monotonic()))

    ended_early = proc.poll() is not None
    hung = False
    if not ended_early:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=a.grace)
        except subprocess.TimeoutExpired:
            hung = True
            proc.kill()
            proc.wait()
    reader.join(timeout=10)
    rc = proc.returncode

    failures = []
    if ended_early:
        failures.append(f"rt-camera ended by itself after {time.monotonic() - start:.1f} s (exit {rc})")
    if hung:
        failures.append(f"rt-camera did not exit within {a.grace:g} s of SIGINT (killed)")
    elif rc != 0:
        failures.append(f"rt-camera exit status {rc}" + (f" (signal {-rc})" if rc < 0 else ""))
    summary = next((SUMMARY_RE.match(l) for l in lines if SUMMARY_RE.match(l)), None)
    frames = int(summary[1]) if summary else 0
    if not summary:
        failures.append("no summary line from rt-camera")
    elif frames <= 0:
        failures.append("rt-camera processed 0 frames")

    before = [kb for t, kb in rss if t <= a.warmup]
    after = [kb for t, kb in rss if t > a.warmup]
    growth = None
    if not before or not after:
        failures.append(f"too few RSS samples ({len(rss)}) around the warm-up")
    else:
        baseline = before[-1]
        growth = max(after) - baseline
        if growth > a.max_growth_kb:
            failures.append(f"RSS grew {growth} kB after warm-up (limit {a.max_growth_kb} kB)")

    rows = per_minute(stats, a.seconds)
    print(f"{'minute':>6} {'s':>3} {'fps':>6} {'p50 med':>8} {'p99 med':>8} {'p99 max':>8}   (ms)")
    for r in rows:
        print(f"{r['minute']:>6} {r['seconds']:>3} {r['fps_mean']:>6.1f} {r['p50_median_ms']:>8.1f} "
              f"{r['p99_median_ms']:>8.1f} {r['p99_max_ms']:>8.1f}")
    if rss:
        print(f"RSS: start {rss[0][1]} kB, at warm-up end {before[-1] if before else '-'} kB, "
              f"max after {max(after) if after else '-'} kB, last {rss[-1][1]} kB, growth "
              f"{growth if growth is not None else '-'} kB (limit {a.max_growth_kb})")
    for l in lines:
        if l.startswith("rt-camera: ") and ("frames in" in l or "per frame" in l or "CPU time" in l or "error" in l):
            print(l)
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("t_s,rss_kb\n")
            f.writelines(f"{t:.2f},{kb}\n" for t, kb in rss)
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"command": cmd, "seconds": a.seconds, "warmup": a.warmup, "rss": rss, "stats": stats,
                       "minutes": rows, "frames": frames, "rss_growth_kb": growth, "exit": rc,
                       "failures": failures}, f, indent=1)
    if failures:
        for msg in failures:
            print("soak: FAIL:", msg)
        if rc != 0:  # show what rt-camera said (a sanitizer report, an error)
            print("\n".join(lines[-40:]))
        return 1
    print(f"soak: PASS: {frames} frames, clean exit, RSS growth {growth} kB <= {a.max_growth_kb} kB after "
          f"{a.warmup:g} s warm-up (latency reported only)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
