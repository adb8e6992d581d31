"""meshfix-vol interrupted mid-run (issue #17): SIGTERM once its progress shows that it is past
reading and checking the input (the "[check  ] done" line, then the first flow line: a run on
the coil has seconds of work left then) must end the process by that signal, with no OUT, no
report and no temporary file left in the output folder (rt_resample/atomic_output.h). No sleep:
the signal follows a progress line, whatever the machine's speed.

usage: sigterm_mid_run.py MESHFIX_VOL IN DIR
"""
import glob
import os
import shutil
import signal
import subprocess
import sys


def main():
    tool, mesh, out_dir = sys.argv[1:4]
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    out, report = os.path.join(out_dir, "c.mesh"), os.path.join(out_dir, "c.json")
    steps = os.path.join(out_dir, "steps")
    proc = subprocess.Popen([tool, mesh, "-o", out, "--report", report, "--keep-intermediate", steps],
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen = []
    past_check = False
    for line in proc.stderr:
        seen.append(line.rstrip())
        if line.startswith("[check  ] done"):
            past_check = True
        elif past_check and line.startswith("[phi"):
            proc.send_signal(signal.SIGTERM)
            break
    else:
        proc.wait()
        sys.exit("meshfix-vol ended (exit %d) before a flow progress line:\n%s" % (proc.returncode, "\n".join(seen)))
    proc.stderr.read()
    rc = proc.wait()
    left = [p for p in glob.glob(os.path.join(out_dir, "**", "*"), recursive=True) if ".tmp-" in os.path.basename(p)]
    left += [p for p in glob.glob(os.path.join(out_dir, "**", ".*"), recursive=True) if ".tmp-" in p]
    failures = []
    if rc != -signal.SIGTERM:
        failures.append("exit status %d, expected death by SIGTERM (-15)" % rc)
    for p in (out, report, os.path.join(out_dir, "c.invalid.mesh")):
        if os.path.exists(p):
            failures.append(p + " exists after SIGTERM")
    if left:
        failures.append("temporary files left: %s" % sorted(set(left)))
    if failures:
        sys.exit("\n".join(failures + ["stderr:"] + seen))
    print("sigterm-ok: died of SIGTERM after '%s', nothing left" % seen[-1])


if __name__ == "__main__":
    main()
