"""meshfix-vol --batch (issue #16 part 3), on a folder this test builds:

  octa.off    a closed convex octahedron: valid (its tet mesh passes --check)
  cube.stl    a closed cube, ASCII STL (a triangle soup: corners merged by the reader): valid
  broken.ply  a PLY header with a vertex count 'abc': unreadable, exit 1, the reader's message
  open.off    the octahedron without one face: rejected at the check (not closed)
  notes.txt, sub/inner.off, .hidden.off   not inputs (extension, subfolder, hidden)

usage: batch_cli.py folder MESHFIX_VOL DIR
         the batch: per-file outputs and reports, the summary (CSV and JSON, parsed here with
         Python's csv and json modules), exit status 1 (two files failed), every good output
         accepted by --check; a rerun without --overwrite keeps the outputs byte for byte (rows
         marked kept); --overwrite redoes them; usage errors (exit 2); a folder of good files
         only: exit 0.
       batch_cli.py crash MESHFIX_VOL COIL DIR
         a file's run dies by SIGSEGV mid-run (sent once its check is done): that file's row says
         crashed (SIGSEGV) with the stage times its log gave, the other file still runs, with
         --overwrite the earlier run's output of the crashed file is gone, the batch writes the
         report the run could not (status crashed), and a rerun keeps that result.
       batch_cli.py sigterm MESHFIX_VOL COIL DIR
         SIGTERM to the batch once a file's progress shows it past the check (a stage-done line
         of the running file, never a sleep): the batch dies by SIGTERM, its running child is
         stopped, nothing partial is left (no temporary file, no log or report of an
         unfinished file), the files not started have no outputs, and a rerun without
         --overwrite does the rest.
"""
import csv
import glob
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys

OCTA = """OFF
6 8 0
1 0 0
-1 0 0
0 1 0
0 -1 0
0 0 1
0 0 -1
3 0 2 4
3 2 1 4
3 1 3 4
3 3 0 4
3 2 0 5
3 1 2 5
3 3 1 5
3 0 3 5
"""


def cube_stl():
    # 12 outward triangles of the unit cube, each corner written out (a soup, as STL is).
    quads = [((0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)), ((0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)),
             ((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)), ((0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)),
             ((0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)), ((1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1))]
    lines = ["solid cube"]
    for a, b, c, d in quads:
        for tri in ((a, b, c), (a, c, d)):
            lines.append("facet normal 0 0 0\nouter loop")
            lines += ["vertex %d %d %d" % p for p in tri]
            lines.append("endloop\nendfacet")
    lines.append("endsolid cube")
    return "\n".join(lines) + "\n"


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def run(args, expect):
    p = subprocess.run(args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != expect:
        sys.exit("%s: exit %d, expected %d\nstderr:\n%s" % (" ".join(args), p.returncode, expect, p.stderr))
    return p.stderr


def temps(folder):
    return sorted(p for p in glob.glob(os.path.join(folder, ".*")) if ".tmp-" in p)


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def expect(cond, what):
    if not cond:
        sys.exit("FAILED: " + what)


def summary(out):
    with open(os.path.join(out, "summary.csv"), newline="") as f:
        rows = {r["file"]: r for r in csv.DictReader(f)}
    with open(os.path.join(out, "summary.json")) as f:
        js = json.load(f)
    return rows, js


def folder(tool, d):
    shutil.rmtree(d, ignore_errors=True)
    src, out = os.path.join(d, "in"), os.path.join(d, "out")
    write(os.path.join(src, "octa.off"), OCTA)
    write(os.path.join(src, "cube.stl"), cube_stl())
    write(os.path.join(src, "broken.ply"), "ply\nformat ascii 1.0\nelement vertex abc\nend_header\n")
    octa = OCTA.splitlines()
    write(os.path.join(src, "open.off"), "\n".join(["OFF", "6 7 0"] + octa[2:-1]) + "\n")
    write(os.path.join(src, "notes.txt"), "not a mesh\n")
    write(os.path.join(src, "sub", "inner.off"), OCTA)
    write(os.path.join(src, ".hidden.off"), OCTA)

    err = run([tool, "--batch", src, "-o", out], 1)
    good, bad = ["cube.stl", "octa.off"], ["broken.ply", "open.off"]
    inputs = sorted(good + bad)
    # Progress: a start line and an end line per file, in the same form on a pipe as on a tty
    # (no carriage returns, no bars).
    for f in inputs:
        expect(("%s: start" % f) in err and ("%s: " % f) in err, "progress lines for " + f + ":\n" + err)
    expect("\r" not in err, "a carriage return in the batch's progress (not a log's lines)")
    # Outputs: a tet mesh for the good files, a report and a log for every file, nothing else.
    for f in good:
        expect(os.path.isfile(os.path.join(out, f + ".mesh")), f + ".mesh missing")
        run([tool, "--check", os.path.join(out, f + ".mesh"), "--against", os.path.join(src, f)], 0)
    for f in inputs:
        for ext in (".json", ".log"):
            expect(os.path.isfile(os.path.join(out, f + ext)), f + ext + " missing")
    for f in bad:
        expect(not glob.glob(os.path.join(out, f + ".*mesh")), "a tet mesh for " + f)
    names = sorted(os.listdir(out))
    expected = sorted([f + e for f in inputs for e in (".json", ".log")] + [f + ".mesh" for f in good] +
                      ["summary.csv", "summary.json"])
    expect(names == expected, "output folder holds %s, expected %s" % (names, expected))
    # The summary: CSV and JSON, the same rows.
    rows, js = summary(out)
    expect(sorted(rows) == inputs, "CSV rows %s" % sorted(rows))
    expect(js["files"] == 4 and js["succeeded"] == 2 and js["failed"] == 2, "JSON totals %s" % js)
    jrows = {r["file"]: r for r in js["rows"]}
    expect(sorted(jrows) == inputs, "JSON rows %s" % sorted(jrows))
    for f in good:
        r, j = rows[f], jrows[f]
        expect(r["verdict"] == "valid" and r["exit"] == "0" and j["ok"] is True, f + ": %s" % r)
        expect(int(r["faces"]) == (8 if f == "octa.off" else 12) and j["faces"] == int(r["faces"]), f + " faces %s" % r)
        expect(int(r["intersecting_pairs"]) == 0, f + " pairs %s" % r)
        expect(int(r["tets"]) > 0 and j["tets"] == int(r["tets"]), f + " tets %s" % r)
        expect(0 < float(r["min_dihedral_deg"]) < 180, f + " min dihedral %s" % r)
        expect(r["omega_seconds"] != "" and r["check_seconds"] != "", f + " stage times %s" % r)
        expect(j["written"] == [os.path.join(out, f + ".mesh")], f + " written %s" % j["written"])
        with open(os.path.join(out, f + ".json")) as fh:
            rep = json.load(fh)
        expect(rep["status"] == "valid" and int(r["tets"]) == rep["tets"], f + ": row and report disagree")
    r = rows["broken.ply"]
    expect(r["verdict"] == "unreadable" and r["exit"] == "1" and r["failed_stage"] == "read", "broken.ply %s" % r)
    expect("abc" in r["reason"] and "vertex" in r["reason"], "broken.ply's reason: " + r["reason"])
    r = rows["open.off"]
    expect(r["verdict"] == "invalid_input" and r["exit"] == "1" and r["failed_stage"] == "check", "open.off %s" % r)
    expect("not closed" in r["reason"], "open.off's reason: " + r["reason"])
    expect(r["faces"] == "7", "open.off has 7 faces; the row of the rejected input says %r" % r["faces"])
    expect(jrows["open.off"]["ok"] is False and jrows["open.off"]["tets"] is None, "open.off JSON %s" % jrows["open.off"])
    # The table on stderr names every file with its verdict.
    for f in inputs:
        expect(any(line.startswith(f) and rows[f]["verdict"] in line for line in err.splitlines()),
               "table row for " + f + ":\n" + err)
    expect(not temps(out), "temporary files left: %s" % temps(out))

    # A rerun without --overwrite keeps every output as it is (byte for byte); rows marked kept.
    before = {n: sha(os.path.join(out, n)) for n in os.listdir(out) if not n.startswith("summary.")}
    err = run([tool, "--batch", src, "-o", out], 1)
    after = {n: sha(os.path.join(out, n)) for n in os.listdir(out) if not n.startswith("summary.")}
    expect(before == after, "a rerun without --overwrite changed outputs")
    rows, js = summary(out)
    expect(all(r["kept"] == "yes" and r["exit"] == "kept" for r in rows.values()), "kept rows %s" % rows)
    expect(rows["octa.off"]["verdict"] == "valid" and rows["open.off"]["verdict"] == "invalid_input",
           "kept rows keep their verdicts %s" % rows)
    expect(err.count("kept") >= 4, "kept lines:\n" + err)
    # --overwrite, two at a time: every file is run again.
    run([tool, "--batch", src, "-o", out, "--overwrite", "--jobs", "2"], 1)
    rows, js = summary(out)
    expect(all(r["kept"] == "no" for r in rows.values()), "after --overwrite %s" % rows)
    expect(js["succeeded"] == 2, "after --overwrite %s" % js)
    expect(not temps(out), "temporary files left: %s" % temps(out))

    # Usage errors: exit 2, nothing run.
    for args, msg in ((["--batch", src], "no output folder"), (["--batch", src, "-o", src], "OUT_DIR is IN_DIR"),
                      (["--batch", os.path.join(d, "missing"), "-o", out], "not a folder"),
                      (["--batch", src, "-o", out, "--format", "obj"], "wants mesh, msh, vtk or node"),
                      (["--batch", src, "-o", out, "--report", "r.json"], "--report is not allowed"),
                      (["--batch", src, "-o", out, "--omega-seconds=nan"], "--omega-seconds: wants a number > 0")):
        e = run([tool] + args, 2)
        expect(msg in e, "%s: message %r not in:\n%s" % (args, msg, e))

    e = subprocess.run([tool, "--batch", "--help"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    expect(e.returncode == 0 and "--file-seconds" in e.stdout and "exit status" in e.stdout,
           "meshfix-vol --batch --help: exit %d\n%s%s" % (e.returncode, e.stdout, e.stderr))

    # Good files only, another format: exit 0.
    src2, out2 = os.path.join(d, "in2"), os.path.join(d, "out2")
    write(os.path.join(src2, "octa.off"), OCTA)
    write(os.path.join(src2, "cube.stl"), cube_stl())
    run([tool, "--batch", src2, "-o", out2, "--format", "vtk", "-q"], 0)
    for f in ("octa.off", "cube.stl"):
        expect(os.path.isfile(os.path.join(out2, f + ".vtk")), f + ".vtk missing")
    print("batch-folder-ok")


def sigterm(tool, coil, d):
    shutil.rmtree(d, ignore_errors=True)
    src, out = os.path.join(d, "in"), os.path.join(d, "out")
    os.makedirs(src)
    # Three copies of the coil, one job: when the first is past its check, the others have not
    # started (their outputs must not exist), and the first has seconds of flow left.
    names = ["a.obj", "b.obj", "c.obj"]
    for n in names:
        shutil.copy(coil, os.path.join(src, n))
    proc = subprocess.Popen([tool, "--batch", src, "-o", out], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    seen = []
    child = None
    for line in proc.stderr:
        seen.append(line.rstrip())
        if line.startswith("[1/3] a.obj: start (pid "):
            child = int(line.split("pid ")[1].rstrip(")\n"))
        if line.startswith("[1/3] a.obj: [check  ] done"):
            proc.send_signal(signal.SIGTERM)
            break
    else:
        proc.wait()
        sys.exit("the batch ended (exit %d) before a.obj's check was done:\n%s" % (proc.returncode, "\n".join(seen)))
    seen += [l.rstrip() for l in proc.stderr]
    rc = proc.wait()
    failures = []
    if rc != -signal.SIGTERM:
        failures.append("exit status %d, expected death by SIGTERM (-15)" % rc)
    if child is None:
        failures.append("no start line with the child's pid")
    else:
        try:
            os.kill(child, 0)
            failures.append("the child %d still runs after the batch died" % child)
        except ProcessLookupError:
            pass
    left = sorted(os.listdir(out))
    if temps(out):
        failures.append("temporary files left: %s" % temps(out))
    # a.obj either finished before the signal reached it (then all its outputs are complete: its
    # report names them) or was stopped (then it left nothing); b and c never started.
    a_files = [n for n in left if n.startswith("a.obj.")]
    if a_files:
        try:
            with open(os.path.join(out, "a.obj.json")) as f:
                rep = json.load(f)
            expect_a = sorted([os.path.basename(p) for p in rep["written"]] + ["a.obj.json", "a.obj.log"])
            if sorted(a_files) != expect_a:
                failures.append("a.obj's files %s are not its report's %s" % (a_files, expect_a))
        except (OSError, ValueError) as e:
            failures.append("a.obj left %s without a readable report (%s)" % (a_files, e))
    others = [n for n in left if not n.startswith("a.obj.")]
    if others:
        failures.append("files of runs that never started, or a summary: %s" % others)
    if not any("interrupted by SIGTERM" in l for l in seen):
        failures.append("no 'interrupted by SIGTERM' message")
    if failures:
        sys.exit("\n".join(failures + ["stderr:"] + seen))
    # A rerun without --overwrite does the rest.
    p = subprocess.run([tool, "--batch", src, "-o", out, "-q"], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    rows, js = summary(out)
    if p.returncode != 0 or js["succeeded"] != 3:
        sys.exit("the rerun: exit %d, %s\n%s" % (p.returncode, js, p.stderr))
    # The file's log (its stderr off a terminal) keeps Ω's events as lines of their own: the path
    # choice and the end, which a rate-limited progress bar used to drop.
    with open(os.path.join(out, "c.obj.log")) as f:
        log = f.read()
    for event in ("[omega  ] Ω: worst triangle area ratio along the path", "[omega  ] Ω: done s=1.0000"):
        if event not in log:
            sys.exit("c.obj.log lacks %r:\n%s" % (event, log))
    print("batch-sigterm-ok: %s; a.obj %s" % (seen[-1][:80], "finished first" if a_files else "stopped, left nothing"))


def crash(tool, coil, d):
    shutil.rmtree(d, ignore_errors=True)
    src, out = os.path.join(d, "in"), os.path.join(d, "out")
    os.makedirs(src)
    shutil.copy(coil, os.path.join(src, "a.obj"))
    write(os.path.join(src, "b.off"), OCTA)
    run([tool, "--batch", src, "-o", out, "-q"], 0)
    # Again with --overwrite; a.obj's run is killed by SIGSEGV once it is past its check (seconds
    # of flow left), as a TetGen crash would end it.
    proc = subprocess.Popen([tool, "--batch", src, "-o", out, "--overwrite"], stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen, child = [], None
    for line in proc.stderr:
        seen.append(line.rstrip())
        if line.startswith("[1/2] a.obj: start (pid "):
            child = int(line.split("pid ")[1].rstrip(")\n"))
        if line.startswith("[1/2] a.obj: [check  ] done") and child:
            os.kill(child, signal.SIGSEGV)
    rc = proc.wait()
    rows, js = summary(out)
    a, b = rows["a.obj"], rows["b.off"]
    failures = []
    if rc != 1:
        failures.append("exit %d, expected 1 (a file failed)" % rc)
    if (a["verdict"], a["exit"]) != ("crashed", "SIGSEGV") or "SIGSEGV" not in a["reason"]:
        failures.append("a.obj's row %s" % a)
    if a["check_seconds"] == "":
        failures.append("a.obj's row lacks the stage times its log gives: %s" % a)
    if b["verdict"] != "valid":
        failures.append("b.off after the crash: %s" % b)
    # The earlier run's a.obj.mesh must not stand beside the crashed run's log; the batch writes
    # the report the run could not.
    left = sorted(n for n in os.listdir(out) if n.startswith("a.obj."))
    if left != ["a.obj.json", "a.obj.log"]:
        failures.append("a.obj's files after the crash: %s (expected its new log and report)" % left)
    else:
        with open(os.path.join(out, "a.obj.json")) as f:
            rep = json.load(f)
        if rep["status"] != "crashed" or rep["exit"] != "SIGSEGV" or rep["written"] != [] or \
                [s["name"] for s in rep["stages"] if s["outcome"] == "ok"][:1] != ["check"]:
            failures.append("a.obj's report after the crash: %s" % rep)
    if temps(out):
        failures.append("temporary files left: %s" % temps(out))
    # A rerun without --overwrite keeps that result like any other.
    if not failures:
        run([tool, "--batch", src, "-o", out, "-q"], 1)
        rows, js = summary(out)
        if (rows["a.obj"]["verdict"], rows["a.obj"]["kept"]) != ("crashed", "yes"):
            failures.append("the rerun's row of a.obj: %s" % rows["a.obj"])
    if failures:
        sys.exit("\n".join(failures + ["stderr:"] + seen))
    print("batch-crash-ok: %s" % a["reason"])


if __name__ == "__main__":
    if sys.argv[1] == "folder":
        folder(sys.argv[2], sys.argv[3])
    elif sys.argv[1] == "crash":
        crash(sys.argv[2], sys.argv[3], sys.argv[4])
    elif sys.argv[1] == "sigterm":
        sigterm(sys.argv[2], sys.argv[3], sys.argv[4])
    else:
        sys.exit(__doc__)
