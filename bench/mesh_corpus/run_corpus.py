#!/usr/bin/python3
"""meshfix-vol on every mesh of the corpus (issue #16 part 2): Debian's libcgal-demo data and
assimp-testmodels, through `meshfix-vol --batch`, one row per model.

  /usr/share/doc/libcgal-dev/data.tar.gz      data/meshes/*.{off,obj,ply,stl} (data/points_3 holds
                                              point sets, data/images 3D images: not surfaces)
  /usr/share/doc/libcgal-dev/demo.tar.gz      listed: no surface mesh (one Medit volume mesh)
  /usr/share/doc/libcgal-dev/examples.tar.gz  listed: no mesh file
  /usr/share/assimp/models/{OFF,PLY,STL,OBJ}  the files with those extensions

Every model is copied into WORK/in (never into the repository) as cgal-NAME or
assimp-FOLDER-NAME, then `nice -n 10 meshfix-vol --batch WORK/in -o WORK/out-TAG` runs with a
per-file wall budget (--file-seconds) and an Ω budget (--omega-seconds), --repair when the tool
has it (--repair auto) or as asked; then `meshfix-vol --check OUT --against IN` (IN: the repaired
surface NAME.repaired.off when there is one) on every output. Prints the table (Markdown) with
faces, intersecting pairs, repairs, stage seconds, tets, min dihedral angle, the --check verdict
and, for each model that does not end VALID, the stage that fails and why.

usage: run_corpus.py [--tool build/release/bin/meshfix-vol] [--work /tmp/qiwarp-mesh-corpus]
                     [--jobs 1] [--file-seconds 120] [--omega-seconds 60] [--repair auto|on|off]
                     [--only REGEX] [--tag TAG] [--table FILE] [--overwrite] [--no-run]
Only subprocess with argument lists (no shell).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
CGAL = "/usr/share/doc/libcgal-dev"
ASSIMP = "/usr/share/assimp/models"
MESH_EXT = (".off", ".obj", ".ply", ".stl")


def inside_repo(path):
    p = os.path.realpath(path)
    return p == REPO or p.startswith(REPO + os.sep)


def extract(work):
    """Copies the corpus into WORK/in; returns {name: source} and notes on what was left out."""
    src = os.path.join(work, "in")
    os.makedirs(src, exist_ok=True)
    models, notes = {}, []
    for archive in ("data.tar.gz", "demo.tar.gz", "examples.tar.gz"):
        path = os.path.join(CGAL, archive)
        if not os.path.exists(path):
            notes.append("%s: missing (install libcgal-demo)" % path)
            continue
        with tarfile.open(path) as tar:
            members = [m for m in tar.getmembers() if m.isfile()]
            meshes = [m for m in members if m.name.lower().endswith(MESH_EXT)]
            taken = [m for m in meshes if m.name.startswith("data/meshes/")]
            skipped = sorted(set(os.path.dirname(m.name) for m in meshes) - {"data/meshes"})
            volume = [m.name for m in members if m.name.lower().endswith(".mesh")]
            notes.append("%s: %d files, %d with a mesh extension, %d taken (data/meshes)%s%s" % (
                archive, len(members), len(meshes), len(taken),
                "; not surfaces: " + ", ".join(skipped) if skipped else "",
                "; volume meshes (not inputs): " + ", ".join(volume) if volume else ""))
            for m in taken:
                name = "cgal-" + os.path.basename(m.name)
                dst = os.path.join(src, name)
                if not os.path.exists(dst):
                    with tar.extractfile(m) as f, open(dst, "wb") as out:
                        shutil.copyfileobj(f, out)
                models[name] = archive + ":" + m.name
    for folder in ("OFF", "PLY", "STL", "OBJ"):
        d = os.path.join(ASSIMP, folder)
        if not os.path.isdir(d):
            notes.append("%s: missing (install assimp-testmodels)" % d)
            continue
        files = sorted(f for f in os.listdir(d) if f.lower().endswith(MESH_EXT) and os.path.isfile(os.path.join(d, f)))
        notes.append("%s: %d files with a mesh extension" % (d, len(files)))
        for f in files:
            name = "assimp-%s-%s" % (folder, f)
            dst = os.path.join(src, name)
            if not os.path.exists(dst):
                shutil.copyfile(os.path.join(d, f), dst)
            models[name] = os.path.join(d, f)
    return models, notes


def tool_has_repair(tool):
    p = subprocess.run([tool, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return "--repair" in p.stdout


def run_batch(args, src, out, repair):
    cmd = ["nice", "-n", "10", args.tool, "--batch", src, "-o", out, "--jobs", str(args.jobs),
           "--file-seconds", str(args.file_seconds), "--omega-seconds", str(args.omega_seconds)]
    if repair:
        cmd.append("--repair")
    if args.overwrite:
        cmd.append("--overwrite")
    log = out + ".log"
    print("running: " + " ".join(cmd), file=sys.stderr, flush=True)
    with open(log, "w") as lf:
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        for line in p.stderr:
            lf.write(line)
            lf.flush()
            if not line.startswith("[") or ": start" in line or ") in " in line:  # per-file start and end
                sys.stderr.write(line)
                sys.stderr.flush()
        return p.wait()


def check(tool, mesh, against):
    p = subprocess.run(["nice", "-n", "10", tool, "--check", mesh, "--against", against],
                       stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return {0: "VALID", 1: "INVALID", 2: "unreadable"}.get(p.returncode, "exit %d" % p.returncode)


CLASSES = (("encloses no volume", "no volume: a flat or doubled sheet, not a solid"),
           ("cannot unfold fold", "--repair refused: a fold it cannot unfold"),
           ("cannot fill holes", "--repair refused: filling makes the surface non-manifold"),
           ("found no triangulation of a hole", "--repair refused: CGAL found no hole triangulation"),
           ("a hole of ", "--repair refused: a hole over --max-hole-edges"),
           ("not closed", "not closed (holes, boundary)"), ("repeats a vertex", "degenerate face (repeated vertex)"),
           ("zero area", "degenerate face (zero area)"), ("duplicates face", "duplicate faces"),
           ("used by no face", "unreferenced vertices"), ("needs at least 4 faces", "fewer than 4 faces"),
           ("not edge-manifold", "not edge-manifold"), ("vertex-manifold", "not vertex-manifold"),
           ("several fans", "not vertex-manifold"), ("not consistently oriented", "inconsistent orientation"),
           ("oriented inward", "inward component (negative winding)"),
           ("negative winding", "fold: negative winding region"), ("relative tolerance", "edges below TetGen's tolerance"))


def classify(row, check):
    """One short class per model: what it ends as, for the totals."""
    if check == "VALID":
        return "VALID"
    v, reason, stage = row["verdict"], row.get("reason") or "", row.get("failed_stage") or ""
    if v == "valid":
        return "valid, but --check: " + (check or "not run")
    if v == "unreadable":
        return "unreadable (not a surface or malformed)"
    if v == "invalid_input":
        for key, name in CLASSES:
            if key in reason:
                return "rejected: " + name
        return "rejected: other"
    if v == "timeout":
        return "over the per-file budget in " + (stage or "?")
    if v == "no_valid_map":
        return "no valid map (Ω)"
    return v + (" in " + stage if stage else "")


def short_reason(row, work):
    """The stage that fails and why, in a table cell."""
    r = (row.get("reason") or "").replace("|", "/").replace("\n", " ")
    r = r.replace(os.path.join(work, "in") + os.sep, "")
    stage = row.get("failed_stage") or ""
    r = re.sub(r"^(meshfix-vol: |map_to_input: )", "", r)
    if len(r) > 150:
        r = r[:147] + "..."
    return (stage + ": " if stage else "") + r


def num(v, fmt="%s"):
    return "-" if v is None else fmt % v


def table(rows, checks, tag, work):
    stages = [s for s in ("repair", "check", "phi", "psi", "tets", "omega") if any(r.get(s + "_seconds") is not None for r in rows)]
    head = ["model", "faces", "pairs", "repairs"] + [{"phi": "Φ", "psi": "Ψ", "omega": "Ω"}.get(s, s) + " s" for s in stages]
    head += ["tets", "min dih °", "--check", "verdict (exit)", "fails at: why"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r["file"], num(r.get("faces")), num(r.get("intersecting_pairs")), r.get("repairs") or "-"]
        cells += [num(r.get(s + "_seconds"), "%.2f") for s in stages]
        cells += [num(r.get("tets")), num(r.get("min_dihedral_deg"), "%.3g"), checks.get(r["file"], "-"),
                  "%s (%s)" % (r["verdict"], r["exit"]), "" if checks.get(r["file"]) == "VALID" else short_reason(r, work)]
        out.append("| " + " | ".join(cells) + " |")
    counts = {}
    for r in rows:
        key = classify(r, checks.get(r["file"]))
        counts[key] = counts.get(key, 0) + 1
    total = ["| %s | %d |" % kv for kv in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))]
    return ("\n".join(out) + "\n\n%s: %d models\n\n| ends as | models |\n|---|---|\n" % (tag, len(rows)) +
            "\n".join(total) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tool", default=os.path.join(REPO, "build", "release", "bin", "meshfix-vol"))
    ap.add_argument("--work", default="/tmp/qiwarp-mesh-corpus")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--file-seconds", type=float, default=120)
    ap.add_argument("--omega-seconds", type=float, default=60)
    ap.add_argument("--repair", choices=("auto", "on", "off"), default="auto")
    ap.add_argument("--only", help="models whose name matches this regular expression")
    ap.add_argument("--tag", help="output folder WORK/out-TAG (default: repair or plain)")
    ap.add_argument("--table", help="also write the Markdown table to this file")
    ap.add_argument("--overwrite", action="store_true", help="redo models with outputs in WORK/out-TAG")
    ap.add_argument("--no-run", action="store_true", help="tabulate WORK/out-TAG as it is")
    args = ap.parse_args()
    if inside_repo(args.work):
        sys.exit("run_corpus.py: the work folder %s is inside the repository; choose one outside" % args.work)
    os.makedirs(args.work, exist_ok=True)
    models, notes = extract(args.work)
    for n in notes:
        print(n, file=sys.stderr)
    repair = {"on": True, "off": False}.get(args.repair)
    if repair is None:
        repair = tool_has_repair(args.tool)
    tag = args.tag or ("repair" if repair else "plain")
    src = os.path.join(args.work, "in")
    if args.only:  # a folder of links to the chosen models
        sel = os.path.join(args.work, "in-" + tag)
        shutil.rmtree(sel, ignore_errors=True)
        os.makedirs(sel)
        for name in sorted(models):
            if re.search(args.only, name):
                os.symlink(os.path.join(src, name), os.path.join(sel, name))
        src = sel
    out = os.path.join(args.work, "out-" + tag)
    if not args.no_run:
        rc = run_batch(args, src, out, repair)
        print("meshfix-vol --batch exit status %d" % rc, file=sys.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    rows = summary["rows"]
    checks = {}
    for r in rows:
        meshes = [w for w in r.get("written") or [] if w.endswith(".mesh") and ".invalid." not in w]
        if r.get("ok") and meshes:
            stem = meshes[0][: -len(".mesh")]
            repaired = stem + ".repaired.off"
            against = repaired if os.path.exists(repaired) else os.path.join(src, r["file"])
            checks[r["file"]] = check(args.tool, meshes[0], against)
    how = "meshfix-vol --batch --jobs %d --file-seconds %g --omega-seconds %g%s (nice -n 10)" % (
        args.jobs, args.file_seconds, args.omega_seconds, " --repair" if repair else "")
    text = table(rows, checks, how, args.work)
    print(text)
    if args.table:
        with open(args.table, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
