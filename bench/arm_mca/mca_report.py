#!/usr/bin/python3
"""Static llvm-mca estimates of the NEON engine's hot loops (issue #14, ARM part).

Compiles rt_resample/src/engine/gather.cpp and prefilter.cpp to aarch64 assembly (with -g), finds
the innermost loops of the N_NEON functions, maps them back to the source lines they come from
(.loc line info), runs llvm-mca on each loop body and prints a Markdown report of the estimated
cycles per loop iteration and per output pixel / sample.

These are STATIC ESTIMATES from LLVM's scheduling models, not timings: no cache misses, no memory
stalls, perfect branch prediction, every load an L1 hit. See bench/arm_mca/README.md.

Usage: /usr/bin/python3 bench/arm_mca/mca_report.py [--out FILE] [--rev REV] [--compilers gcc,clang]
Standard library only; every tool is run with an argument list (no shell).
"""
import argparse
import datetime
import io
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile

REPO = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SRC = os.path.join(REPO, "rt_resample")
HWY_INCLUDE = "/usr/include/hwy"
NEON_LANES = 4  # 128-bit NEON: 4 float / int32 lanes

# The flags of the real aarch64 cross build (build/pkg-aarch64/aarch64/compile_commands.json:
# aarch64-linux-gnu-g++ -I rt_resample/include -I rt_resample -isystem <dir with hwy/> -O3
# -DNDEBUG -fPIC -fno-semantic-interposition -std=c++17), minus the warnings, plus -g (line info;
# it does not change the generated code) and -mcpu. The SVE targets are disabled: this report is
# about the N_NEON code only, and it halves GCC's compile time.
COMMON_FLAGS = ["-O3", "-DNDEBUG", "-fPIC", "-fno-semantic-interposition", "-std=c++17", "-w", "-g",
                "-DHWY_DISABLED_TARGETS=(HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)"]
COMPILERS = {
    "gcc": ["aarch64-linux-gnu-g++"],
    "clang": ["clang++-14", "--target=aarch64-linux-gnu"],
}
CPUS = ["cortex-a76", "cortex-a72"]
MCA14 = "llvm-mca-14"
# A newer llvm-mca with the Neoverse N1 model (N1 is the server version of the Cortex-A76 core):
# LLVM 14 (and still 19) maps -mcpu=cortex-a76 and cortex-a72 to the Cortex-A57 model.
MCA_N1_CANDIDATES = ["llvm-mca-19", "llvm-mca-18", "llvm-mca-17"]

# The loops to report. asm: regexes on the demangled N_NEON function, first match wins; func: the
# source function the loop is written in; anchor: regexes found one after the other inside that
# function, the last one on the `for` line of the loop (its body is the loop's source range);
# iters_per_unit: source loop iterations per unit and the unit; sig: see TBL_OPS; alternate: the loop's paths alternate from one
# iteration to the next (the `rr & 1` accumulator choice): their mean is reported.
# PrefilterPlane is a template GCC keeps out of line; clang inlines it into its callers.
F32_PLANE = [r"N_NEON::PrefilterPlane<[^>]*FloatArith, false", r"N_NEON::PrefilterPlane<[^>]*FloatArith",
             r"N_NEON::PrefilterPieceF32\(", r"N_NEON::PrefilterF32\("]
Q15_PLANE = [r"N_NEON::PrefilterPlane<[^>]*FixedArith", r"N_NEON::PrefilterPieceFixed\(",
             r"N_NEON::PrefilterFixed\("]
# How many source iterations a compiled iteration holds (compilers unroll): counted by the
# instructions one source iteration has a known number of: 2 TBL per tap and window row in the
# tile gathers (Lookup2 from two table registers), the vector multiplies (float: one per product;
# Q15: two per product, FixedArith::Mul) in the others.
TBL_OPS = r"^tbl$"
MUL_OPS = r"^(fmul|fmla|fmls|mul|mla|mls)$"
W_ROW = "{W} iterations (window rows, one-row tile: R = W) per chunk of 4 pixels and channel"
TARGETS = [
    dict(key="f32_tile_w2", file="gather.cpp", label="gather f32 tile, W=2 (bilinear-class)",
         asm=[r"N_NEON::GatherRowF32T<2>\("], func="TileSumF32", anchor=[r"for \(int rr = 0"],
         iters_per_unit=2 / NEON_LANES, unit="pixel·channel", note=W_ROW.format(W=2), alternate=True, sig=(TBL_OPS, 2 * 2)),
    dict(key="f32_tile_w3", file="gather.cpp", label="gather f32 tile, W=3 (sacht-quadratic)",
         asm=[r"N_NEON::GatherRowF32T<3>\("], func="TileSumF32", anchor=[r"for \(int rr = 0"],
         iters_per_unit=3 / NEON_LANES, unit="pixel·channel", note=W_ROW.format(W=3), alternate=True, sig=(TBL_OPS, 2 * 3)),
    dict(key="f32_tile_w4", file="gather.cpp", label="gather f32 tile, W=4 (sacht-cubic)",
         asm=[r"N_NEON::GatherRowF32T<4>\("], func="TileSumF32", anchor=[r"for \(int rr = 0"],
         iters_per_unit=4 / NEON_LANES, unit="pixel·channel", note=W_ROW.format(W=4), alternate=True, sig=(TBL_OPS, 2 * 4)),
    dict(key="f32_gather_w3", file="gather.cpp", label="gather f32 off-tile (lane gathers), W=3",
         asm=[r"N_NEON::GatherRowF32T<3>\("], func="GatherRowF32T",
         anchor=[r"Off the tile path", r"for \(int c = 0"], iters_per_unit=1 / NEON_LANES,
         unit="pixel·channel", note="1 iteration (one channel, W² = 9 taps) per chunk of 4 pixels",
         alternate=False, sig=(MUL_OPS, 9 + 3)),
    dict(key="fixed_tile_w3", file="gather.cpp", label="gather fixed-point tile, W=3",
         asm=[r"N_NEON::GatherRowFixedT<3>\("], func="TileChannelsFixed", anchor=[r"for \(int rr = 0"],
         iters_per_unit=3 / NEON_LANES, unit="pixel·channel", note=W_ROW.format(W=3), alternate=False,
         sig=(TBL_OPS, 2 * 2)),  # two taps per lookup: 2 TBL per pair, ceil(3 / 2) = 2 pairs per window row
    dict(key="f32_row_fwd", file="prefilter.cpp", label="prefilter f32 vertical forward (RowForward, m=2)",
         asm=F32_PLANE,
         func="RowForward", anchor=[r"if \(m == 2", r"for \("], iters_per_unit=1 / NEON_LANES,
         unit="sample·pass", note="1 iteration per 4 samples of a row", alternate=False, sig=(MUL_OPS, 2)),
    dict(key="f32_row_bwd", file="prefilter.cpp", label="prefilter f32 vertical backward (RowBackward, m=2)",
         asm=F32_PLANE,
         func="RowBackward", anchor=[r"if \(m == 2", r"for \("], iters_per_unit=1 / NEON_LANES,
         unit="sample·pass", note="1 iteration per 4 samples of a row", alternate=False, sig=(MUL_OPS, 3)),
    dict(key="f32_line_fwd4", file="prefilter.cpp", label="prefilter f32 horizontal forward (LineForward4)",
         asm=F32_PLANE,
         func="LineForward4", anchor=[r"for \("], iters_per_unit=1 / (4 * NEON_LANES),
         unit="sample·pass", note="1 iteration per 16 samples (4 bands × 4 rows, one column)",
         alternate=False, sig=(MUL_OPS, 4 * 2)),
    dict(key="f32_line_bwd4", file="prefilter.cpp", label="prefilter f32 horizontal backward (LineBackward4)",
         asm=F32_PLANE,
         func="LineBackward4", anchor=[r"for \("], iters_per_unit=1 / (4 * NEON_LANES),
         unit="sample·pass", note="1 iteration per 16 samples (4 bands × 4 rows, one column)",
         alternate=False, sig=(MUL_OPS, 4 * 3)),
    dict(key="q15_row_fwd", file="prefilter.cpp", label="prefilter Q15 vertical forward (RowForward, m=2)",
         asm=Q15_PLANE, func="RowForward", anchor=[r"if \(m == 2", r"for \("],
         iters_per_unit=1 / NEON_LANES, unit="sample·pass", note="1 iteration per 4 samples of a row",
         alternate=False, sig=(MUL_OPS, 2 * 2)),
    dict(key="q15_row_bwd", file="prefilter.cpp", label="prefilter Q15 vertical backward (RowBackward, m=2)",
         asm=Q15_PLANE, func="RowBackward", anchor=[r"if \(m == 2", r"for \("],
         iters_per_unit=1 / NEON_LANES, unit="sample·pass", note="1 iteration per 4 samples of a row",
         alternate=False, sig=(MUL_OPS, 3 * 2)),
    dict(key="q15_line_fwd4", file="prefilter.cpp", label="prefilter Q15 horizontal forward (LineForward4)",
         asm=Q15_PLANE, func="LineForward4", anchor=[r"for \("],
         iters_per_unit=1 / (4 * NEON_LANES), unit="sample·pass",
         note="1 iteration per 16 samples (4 bands × 4 rows, one column)", alternate=False, sig=(MUL_OPS, 4 * 2 * 2)),
    dict(key="q15_line_bwd4", file="prefilter.cpp", label="prefilter Q15 horizontal backward (LineBackward4)",
         asm=Q15_PLANE, func="LineBackward4", anchor=[r"for \("],
         iters_per_unit=1 / (4 * NEON_LANES), unit="sample·pass",
         note="1 iteration per 16 samples (4 bands × 4 rows, one column)", alternate=False, sig=(MUL_OPS, 4 * 3 * 2)),
]


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


def nice(cmd):
    return ["nice", "-n", "10"] + cmd if shutil.which("nice") else cmd


# ----------------------------------------------------------------------------- source ranges
def strip_code(line):
    """A source line without comments and literals (for brace counting)."""
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
    return line.split("//", 1)[0]


def brace_end(lines, start):
    """Index of the line closing the first '{' at or after line `start`."""
    depth, opened = 0, False
    for i in range(start, len(lines)):
        for ch in strip_code(lines[i]):
            if ch == "{":
                depth, opened = depth + 1, True
            elif ch == "}":
                depth -= 1
                if opened and depth == 0:
                    return i
    raise ValueError("unbalanced braces from line %d" % (start + 1))


def function_range(lines, name):
    """1-based (first, last) lines of the definition of function `name`."""
    pat = re.compile(r"^(?:[A-Za-z_][\w:<>,\s*&]*\s)?%s\s*\(" % re.escape(name))
    for i, l in enumerate(lines):
        if not pat.match(l) or l.startswith((" ", "\t")):
            continue
        # A definition: '{' comes before any ';' from here on.
        for j in range(i, min(i + 12, len(lines))):
            code = strip_code(lines[j])
            if "{" in code or ";" in code:
                if "{" in code and ("}" not in code or code.index("{") < code.find(";") or ";" not in code):
                    return i + 1, brace_end(lines, i) + 1
                break
    raise ValueError("no definition of %s" % name)


def anchor_range(lines, func, anchor):
    f0, f1 = function_range(lines, func)
    i = f0 - 1
    for k, rx in enumerate(anchor):
        pat = re.compile(rx)
        while i < f1 and not pat.search(lines[i]):
            i += 1
        if i >= f1:
            raise ValueError("anchor %r not found in %s" % (rx, func))
        if k + 1 < len(anchor):
            i += 1
    return (f0, f1), (i + 1, brace_end(lines, i) + 1)


# ----------------------------------------------------------------------------- assembly
COND = "eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le"
RE_BCOND = re.compile(r"^b\.?(%s)$" % COND)
RE_LABEL = re.compile(r"^([.$\w]+):(.*)$")


class Insn:
    __slots__ = ("text", "op", "args", "loc")

    def __init__(self, text, loc):
        self.text = text
        parts = text.split(None, 1)
        self.op = parts[0].lower()
        self.args = parts[1] if len(parts) > 1 else ""
        self.loc = loc

    def target(self):
        """Branch target label, or None."""
        a = [x.strip() for x in self.args.split(",")]
        if self.op == "b" or RE_BCOND.match(self.op):
            return a[0]
        if self.op in ("cbz", "cbnz"):
            return a[1] if len(a) > 1 else None
        if self.op in ("tbz", "tbnz"):
            return a[2] if len(a) > 2 else None
        return None

    def is_cond(self):
        return bool(RE_BCOND.match(self.op)) or self.op in ("cbz", "cbnz", "tbz", "tbnz")

    def ends_flow(self):
        return self.op in ("b", "br", "ret", "brk") or self.op.startswith("ret")


def parse_asm(path):
    """{symbol: [items]} (items: ('label', name) or ('insn', Insn)), and {file number: path}."""
    files, funcs, types = {}, {}, set()
    with open(path, encoding="utf-8", errors="replace") as fh:
        text = fh.read().split("\n")
    for l in text:
        s = l.strip()
        if s.startswith(".type") and ("function" in s):
            types.add(s[len(".type"):].split(",")[0].strip())
    cur, loc = None, None
    for l in text:
        s = l.split("//", 1)[0].strip()
        if not s:
            continue
        if s.startswith(".file"):
            m = re.match(r'\.file\s+(\d+)\s+"([^"]*)"(?:\s+"([^"]*)")?', s)
            if m:
                d, f = m.group(2), m.group(3)
                files[int(m.group(1))] = os.path.join(d, f) if f else d
            continue
        m = RE_LABEL.match(s)
        if m and not s.startswith("."):
            if m.group(1) in types:
                cur = m.group(1)
                funcs[cur] = []
                loc = None
                continue
        if cur is None:
            continue
        if s.startswith(".size") and cur in s:
            cur = None
            continue
        if m:
            funcs[cur].append(("label", m.group(1)))
            s = m.group(2).strip()
            if not s:
                continue
        if s.startswith(".loc"):
            p = s.split()
            loc = (int(p[1]), int(p[2]))
            continue
        if s.startswith("."):
            continue
        funcs[cur].append(("insn", Insn(re.sub(r"\s+", " ", s, count=1).replace(" ", "\t", 1), loc)))
    return funcs, files


def demangle(names):
    tool = shutil.which("llvm-cxxfilt-14") or shutil.which("c++filt") or shutil.which("aarch64-linux-gnu-c++filt")
    if not tool:
        return {n: n for n in names}
    r = run([tool], input="\n".join(names) + "\n")
    out = r.stdout.split("\n")
    return {n: (out[i] if i < len(out) else n) for i, n in enumerate(names)}


class Block:
    def __init__(self, idx):
        self.idx, self.labels, self.insns, self.succ = idx, [], [], []


def build_cfg(items):
    targets = {i.target() for k, i in items if k == "insn" and i.target()}
    blocks, cur = [], Block(0)
    for kind, x in items:
        if kind == "label":
            if x in targets and (cur.insns or cur.labels):
                blocks.append(cur)
                cur = Block(len(blocks))
            if x in targets:
                cur.labels.append(x)
            continue
        cur.insns.append(x)
        if x.target() or x.ends_flow():
            blocks.append(cur)
            cur = Block(len(blocks))
    if cur.insns or cur.labels:
        blocks.append(cur)
    by_label = {l: b.idx for b in blocks for l in b.labels}
    for b in blocks:
        last = b.insns[-1] if b.insns else None
        t = last.target() if last else None
        if t in by_label:
            b.succ.append(by_label[t])
        if (last is None or not last.ends_flow()) and b.idx + 1 < len(blocks):
            if not (last and last.op == "b"):
                b.succ.append(b.idx + 1)
    return blocks


def innermost_loops(blocks):
    n = len(blocks)
    pred = [[] for _ in range(n)]
    for b in blocks:
        for s in b.succ:
            pred[s].append(b.idx)
    # Reachable set and iterative dominators.
    reach, stack = set(), [0]
    while stack:
        x = stack.pop()
        if x in reach:
            continue
        reach.add(x)
        stack.extend(blocks[x].succ)
    order = sorted(reach)
    dom = {x: set(reach) for x in order}
    dom[0] = {0}
    changed = True
    while changed:
        changed = False
        for x in order:
            if x == 0:
                continue
            ps = [p for p in pred[x] if p in reach]
            new = set.intersection(*(dom[p] for p in ps)) if ps else set()
            new = new | {x}
            if new != dom[x]:
                dom[x], changed = new, True
    loops = {}
    for u in order:
        for h in blocks[u].succ:
            if h in dom[u]:  # back edge u -> h
                body, st = {h}, [u]
                while st:
                    x = st.pop()
                    if x in body:
                        continue
                    body.add(x)
                    st.extend(p for p in pred[x] if p in reach)
                loops.setdefault(h, set()).update(body)
    return [(h, body) for h, body in loops.items()
            if not any(o != h and o in body for o in loops)]


def loop_paths(blocks, header, body, limit=32):
    """Simple paths header -> ... -> back to header inside the loop body (lists of blocks)."""
    paths, stack = [], [(header, [header])]
    while stack and len(paths) < limit:
        x, path = stack.pop()
        for s in blocks[x].succ:
            if s == header:
                paths.append(path)
            elif s in body and s not in path:
                stack.append((s, path + [s]))
    return paths


# ----------------------------------------------------------------------------- selection
def classify(blocks, files, main_file, loops, frange, arange):
    """Loops of the function whose main-file lines are in the anchor's range (not elsewhere in
    the function): [(header, body, score)]."""
    main_ids = {k for k, v in files.items() if os.path.realpath(v) == os.path.realpath(main_file)}
    out = []
    for h, body in loops:
        inside = outside = 0
        for b in body:
            for i in blocks[b].insns:
                if not i.loc or i.loc[0] not in main_ids:
                    continue
                ln = i.loc[1]
                if arange[0] <= ln <= arange[1]:
                    inside += 1
                elif frange[0] <= ln <= frange[1]:
                    outside += 1
        if inside and outside <= 0.1 * (inside + outside):
            out.append((h, body, inside))
    out.sort(key=lambda t: -t[2])
    return out


def source_lines(blocks, files, paths):
    """{(file, line): instruction count} over the blocks of the paths."""
    seen, cnt = set(), {}
    for p in paths:
        for b in p:
            if b in seen:
                continue
            seen.add(b)
            for i in blocks[b].insns:
                if i.loc and i.loc[0] in files:
                    k = (files[i.loc[0]], i.loc[1])
                    cnt[k] = cnt.get(k, 0) + 1
    return cnt


# ----------------------------------------------------------------------------- llvm-mca
def mca_region_text(name, insns):
    lines = ["# LLVM-MCA-BEGIN %s" % name]
    lines += ["\t" + i.text for i in insns]
    lines.append("# LLVM-MCA-END")
    return "\n".join(lines)


def parse_mca(out):
    """{region name: stats}."""
    res = {}
    chunks = re.split(r"\n\[\d+\] Code Region - ", "\n" + out)
    for ch in chunks[1:]:
        name = ch.split("\n", 1)[0].strip()
        st = {}
        for key, rx in (("iterations", r"Iterations:\s+(\d+)"), ("instructions", r"Instructions:\s+(\d+)"),
                        ("cycles", r"Total Cycles:\s+(\d+)"), ("uops", r"Total uOps:\s+(\d+)"),
                        ("rthroughput", r"Block RThroughput:\s+([\d.]+)"),
                        ("dispatch", r"Dispatch Width:\s+(\d+)")):
            m = re.search(rx, ch)
            st[key] = float(m.group(1)) if m else None
        resources = re.findall(r"^\[([\d.]+)\]\s+-\s+(\S+)", ch, re.M)
        names = [r[1] for r in resources]
        st["model"] = names[0].split("Unit")[0] if names and "Unit" in names[0] else "?"
        m = re.search(r"Resource pressure per iteration:\n[^\n]*\n([^\n]*)", ch)
        pressure, units = {}, {}
        if m:
            vals = m.group(1).split()
            for nm, v in zip(names, vals):
                pressure[nm] = pressure.get(nm, 0.0) + (0.0 if v == "-" else float(v))
                units[nm] = units.get(nm, 0) + 1
        st["pressure"] = pressure  # summed over the units of a name
        st["units"] = units
        # Per instruction pressure, summed by mnemonic.
        by_op = {}
        m = re.search(r"Resource pressure by instruction:\n[^\n]*\n(.*?)(?:\n\n|\Z)", ch, re.S)
        if m:
            for row in m.group(1).split("\n"):
                tok = row.split()
                if len(tok) <= len(names):
                    continue
                vals, op = tok[:len(names)], tok[len(names)]
                for nm, v in zip(names, vals):
                    if v != "-":
                        by_op.setdefault(nm, {}).setdefault(op, 0.0)
                        by_op[nm][op] += float(v)
        st["by_op"] = by_op
        res[name] = st
    return res


def run_mca(tool, cpu, regions, workdir, tag):
    path = os.path.join(workdir, "mca_%s_%s.s" % (tag, cpu))
    with open(path, "w") as fh:
        fh.write("\n".join(mca_region_text(n, ins) for n, ins in regions) + "\n")
    r = run(nice([tool, "-mtriple=aarch64-linux-gnu", "-mcpu=" + cpu, "-iterations=200", path]))
    with open(path + ".out", "w") as fh:
        fh.write(r.stdout + r.stderr)
    if r.returncode != 0:
        raise RuntimeError("%s failed on %s:\n%s" % (tool, path, r.stderr[-3000:]))
    return parse_mca(r.stdout)


# ----------------------------------------------------------------------------- main
def compile_asm(compiler, cpu, src, out, root):
    cmd = COMPILERS[compiler] + ["-mcpu=" + cpu, "-I" + os.path.join(root, "include"), "-I" + root,
                                 "-isystem", os.path.dirname(out) + "/inc"] + COMMON_FLAGS + ["-S", src, "-o", out]
    r = run(nice(cmd))
    if r.returncode != 0:
        raise RuntimeError("compile failed: %s\n%s" % (" ".join(cmd), r.stderr[-4000:]))
    return cmd


def compiler_version(compiler):
    r = run([COMPILERS[compiler][0], "--version"])
    return r.stdout.split("\n", 1)[0].strip()


def mca_version(tool):
    r = run([tool, "--version"])
    m = re.search(r"LLVM version ([\d.]+)", r.stdout)
    return m.group(1) if m else "?"


def fmt(x, nd=2):
    return "—" if x is None else ("%.*f" % (nd, x))


def short_op_mix(insns):
    groups = [("tbl", lambda o: o.startswith("tbl")), ("fmul/fmla/fmls/fadd", lambda o: o in (
        "fmla", "fmls", "fmul", "fadd", "fsub")), ("bit/bif/bsl", lambda o: o in ("bit", "bif", "bsl")),
        ("mul/mla", lambda o: o in ("mul", "mla", "mls")), ("ld", lambda o: o.startswith(("ld", "ldr", "ldp", "ldu"))),
        ("st", lambda o: o.startswith(("st", "str", "stp", "stn")))]
    parts = []
    for name, pred in groups:
        n = sum(1 for i in insns if pred(i.op))
        if n:
            parts.append("%d %s" % (n, name))
    return ", ".join(parts)


def bottleneck(st):
    """The busiest resource (per unit, per source iteration) and what keeps it busy."""
    p, units, per = st["pressure"], st["units"], st["per"]
    if not p:
        return "?"
    load = {k: v / units[k] / per for k, v in p.items()}  # cycles per unit and iteration
    top = max(load.values())
    names = [k for k, v in load.items() if v >= top - 0.05]
    ops = {}
    for nm in names:
        for op, v in st["by_op"].get(nm, {}).items():
            ops[op] = ops.get(op, 0.0) + v / per / sum(units[n] for n in names)
    opstr = ", ".join("%s %.1f" % (o, v) for o, v in sorted(ops.items(), key=lambda t: -t[1])[:3])
    label = "+".join(n.replace(st["model"] + "Unit", "") + ("×%d" % units[n] if units[n] > 1 else "")
                     for n in names)
    text = "%s %.1f c (%s)" % (label, top, opstr)
    disp = st["uops"] / st["iterations"] / per / st["dispatch"] if st.get("dispatch") else 0
    if disp >= top - 0.05:
        text = "dispatch %.1f c (%.0f uops at width %d); %s" % (
            disp, st["uops"] / st["iterations"] / per, st["dispatch"], text)
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", help="also write the Markdown report to this file")
    ap.add_argument("--compilers", default="gcc,clang", help="comma list of gcc, clang (default both)")
    ap.add_argument("--n1-mca", default="auto",
                    help="llvm-mca with a Neoverse-N1 model for an extra A76-class column ('auto': "
                         "llvm-mca-19/18/17 if installed, 'none': skip)")
    ap.add_argument("--rev", help="analyse the sources of this git revision (e.g. HEAD) instead of the work tree")
    ap.add_argument("--keep", help="keep the assembly and llvm-mca outputs in this directory")
    args = ap.parse_args()
    compilers = [c.strip() for c in args.compilers.split(",") if c.strip()]
    for c in compilers:
        if c not in COMPILERS:
            ap.error("unknown compiler %s" % c)
    for tool in [MCA14] + [COMPILERS[c][0] for c in compilers]:
        if not shutil.which(tool):
            sys.exit("mca_report: %s not found" % tool)
    n1 = None
    if args.n1_mca == "auto":
        n1 = next((t for t in MCA_N1_CANDIDATES if shutil.which(t)), None)
    elif args.n1_mca != "none":
        n1 = args.n1_mca
    if n1:  # only if it really has the model
        probe = run([n1, "-mtriple=aarch64-linux-gnu", "-mcpu=neoverse-n1"], input="\tadd x0, x0, x1\n")
        if "N1Unit" not in probe.stdout:
            n1 = None

    work = args.keep or tempfile.mkdtemp(prefix="arm_mca_")
    os.makedirs(work, exist_ok=True)
    os.makedirs(os.path.join(work, "inc"), exist_ok=True)
    link = os.path.join(work, "inc", "hwy")
    if not os.path.exists(link):
        os.symlink(HWY_INCLUDE, link)

    root = SRC
    if args.rev:  # resolved once: the branch may move while this runs
        args.rev = run(["git", "-C", REPO, "rev-parse", "--verify", args.rev + "^{commit}"]).stdout.strip() or args.rev
    if args.rev:
        # The engine sources of a commit (git archive), not the work tree.
        r = subprocess.run(["git", "-C", REPO, "archive", "--format=tar", args.rev, "rt_resample"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        if r.returncode != 0:
            sys.exit("mca_report: git archive %s failed: %s" % (args.rev, r.stderr.decode(errors="replace")))
        dest = os.path.join(work, "src")
        shutil.rmtree(dest, ignore_errors=True)
        with tarfile.open(fileobj=io.BytesIO(r.stdout)) as tf:
            tf.extractall(dest)
        root = os.path.join(dest, "rt_resample")

    src_lines = {}
    for f in ("gather.cpp", "prefilter.cpp"):
        with open(os.path.join(root, "src", "engine", f), encoding="utf-8") as fh:
            src_lines[f] = fh.read().split("\n")
    ranges = {}
    for t in TARGETS:
        ranges[t["key"]] = anchor_range(src_lines[t["file"]], t["func"], t["anchor"])

    # Models: (column name, compile cpu, mca tool, mca cpu)
    models = [("A76", "cortex-a76", MCA14, "cortex-a76"), ("A72", "cortex-a72", MCA14, "cortex-a72")]
    if n1:
        models.append(("N1", "cortex-a76", n1, "neoverse-n1"))
    results = {}   # (compiler, key, model) -> dict
    found = {}     # (compiler, cpu, key) -> info
    commands = {}
    for comp in compilers:
        for cpu in CPUS:
            for f in ("gather.cpp", "prefilter.cpp"):
                src = os.path.join(root, "src", "engine", f)
                asm = os.path.join(work, "%s_%s_%s.s" % (comp, cpu, f[:-4]))
                commands[comp] = compile_asm(comp, cpu, src, asm, root)
                funcs, files = parse_asm(asm)
                dm = demangle(list(funcs))
                regions = []
                for t in (t for t in TARGETS if t["file"] == f):
                    sym = None
                    for rx in t["asm"]:
                        sym = next((s for s in funcs if re.search(rx, dm[s])), None)
                        if sym:
                            break
                    if not sym:
                        found[(comp, cpu, t["key"])] = dict(error="no N_NEON function matching %s" % t["asm"])
                        continue
                    blocks = build_cfg(funcs[sym])
                    loops = innermost_loops(blocks)
                    frange, arange = ranges[t["key"]]
                    cands = classify(blocks, files, src, loops, frange, arange)
                    if not cands:
                        found[(comp, cpu, t["key"])] = dict(error="no innermost loop maps to %s:%d-%d" % (f, *arange))
                        continue
                    h, body, _ = cands[0]
                    paths = loop_paths(blocks, h, body)
                    cold = [p for p in paths if any(i.op in ("bl", "blr") for b in p for i in blocks[b].insns)]
                    hot = [p for p in paths if p not in cold] or paths
                    if t["alternate"]:
                        use = [hot]                 # one region: all paths back to back
                    else:
                        use = [[max(hot, key=lambda p: sum(len(blocks[b].insns) for b in p))]]
                    ins = [i for p in use[0] for b in p for i in blocks[b].insns]
                    name = t["key"]
                    regions.append((name, ins))
                    # Source iterations in the region (paths back to back, unrolling).
                    sig_rx, sig_n = t["sig"]
                    nsig = sum(1 for i in ins if re.match(sig_rx, i.op))
                    iters = max(1, round(nsig / sig_n))
                    unroll_note = ""
                    if nsig != iters * sig_n:
                        unroll_note = "%d signature instructions (%s), not a multiple of %d" % (nsig, sig_rx, sig_n)
                    found[(comp, cpu, t["key"])] = dict(
                        sym=dm[sym], paths=len(paths), cold=len(cold), used=len(use[0]), ninsn=len(ins),
                        iters=iters, unroll_note=unroll_note,
                        others=len(cands) - 1, lines=source_lines(blocks, files, use[0]), insns=ins,
                        mix=short_op_mix(ins), arange=arange)
                for (mname, ccpu, tool, mcpu) in models:
                    if ccpu != cpu or not regions:
                        continue
                    st = run_mca(tool, mcpu, regions, work, "%s_%s_%s" % (comp, f[:-4], mname))
                    for name, _ in regions:
                        info = found[(comp, cpu, name)]
                        s = st.get(name)
                        if s is None:
                            continue
                        per = info["iters"]  # source loop iterations in the region
                        s["per"] = per
                        s["cyc_iter"] = s["cycles"] / s["iterations"] / per
                        s["rt_iter"] = s["rthroughput"] / per
                        results[(comp, name, mname)] = s

    # ------------------------------------------------------------------ report
    out = []
    w = out.append
    head = run(["git", "-C", REPO, "rev-parse", "--short", args.rev or "HEAD"]).stdout.strip()
    dirty = "" if args.rev else run(["git", "-C", REPO, "status", "--porcelain", "--", "rt_resample"]).stdout.strip()
    w("# llvm-mca static estimates of the NEON hot loops")
    w("")
    w("Generated by `bench/arm_mca/mca_report.py` on %s, sources at %s%s." % (
        datetime.date.today().isoformat(), head, " (with uncommitted changes)" if dirty else ""))
    w("")
    w("**Static estimates from LLVM's scheduling models, not timings** (no cache misses, no memory stalls,")
    w("every load an L1 hit, branches predicted). Cycles per output pixel and channel (gather) or per sample and")
    w("pass (prefilter) = cycles per loop iteration × iterations per unit; the work outside the innermost loop")
    w("(per-chunk weights, tile set-up, row pointers) is not counted.")
    w("")
    w("Compilers: " + "; ".join("%s: `%s`" % (c, compiler_version(c)) for c in compilers) + ".")
    w("")
    for c in compilers:
        cmd = [x for x in commands[c] if not x.startswith(("-I", "/", work)) and x not in ("-isystem", "-S", "-o")]
        w("- %s flags: `%s` (-mcpu=cortex-a76 for the A76/N1 columns, cortex-a72 for A72)" % (
            c, " ".join(x for x in cmd if not x.startswith("-mcpu"))))
    w("")
    models_used = {}
    for (comp, name, m), s in results.items():
        models_used[m] = s["model"]
    w("Models: " + "; ".join(
        "%s = `%s -mcpu=%s` (LLVM %s, scheduling model: %s)" % (m, tool, mcpu, mca_version(tool), models_used.get(m, "?"))
        for (m, _, tool, mcpu) in models) + ".")
    if models_used.get("A76") == models_used.get("A72"):
        w("")
        w("Note: LLVM %s has no Cortex-A76 or Cortex-A72 model; both -mcpu values fall back to the Cortex-A57 "
          "model, so the A76 and A72 columns differ only by the code the compiler generated for each -mcpu. "
          "The A57 model issues a 128-bit FP/ASIMD operation on both FP pipes (A57/A72 have 64-bit-wide FP "
          "pipes), which a Cortex-A76 does not%s." % (
              mca_version(MCA14), "; the N1 column (Neoverse N1, the server version of the A76 core) is the better "
              "A76 estimate" if n1 else ""))
    w("")
    w("## Estimated cycles per unit (from the simulated cycles / iterations)")
    w("")
    cols = [(c, m[0]) for c in compilers for m in models]
    w("| loop | unit | " + " | ".join("%s %s" % cm for cm in cols) + " |")
    w("|---|---|" + "---:|" * len(cols))
    for t in TARGETS:
        cells = []
        for c, m in cols:
            s = results.get((c, t["key"], m))
            cells.append(fmt(s["cyc_iter"] * t["iters_per_unit"]) if s else "n/a")
        w("| %s | %s | %s |" % (t["label"], t["unit"], " | ".join(cells)))
    w("")
    w("## Details per loop")
    w("")
    w("c/iter: cycles per loop iteration, simulated (`Total Cycles / Iterations`, 200 iterations, loop-carried "
      "dependencies included) and `Block RThroughput` (resource bound only); bottleneck: the most used "
      "resource of the model, its cycles per iteration and the instructions that use it most.")
    w("")
    w("| loop | compiler | model | insns/iter | c/iter sim | c/iter RThroughput | iterations per unit | c/unit sim | c/unit RThr | bottleneck |")
    w("|---|---|---|---:|---:|---:|---|---:|---:|---|")
    for t in TARGETS:
        for c in compilers:
            for m in models:
                s = results.get((c, t["key"], m[0]))
                info = found.get((c, m[1], t["key"]), {})
                if not s:
                    w("| %s | %s | %s | | | | | | | %s |" % (t["label"], c, m[0], info.get("error", "n/a")))
                    continue
                w("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    t["label"], c, m[0], fmt(info["ninsn"] / info["iters"], 1), fmt(s["cyc_iter"]),
                    fmt(s["rt_iter"]), t["note"], fmt(s["cyc_iter"] * t["iters_per_unit"]),
                    fmt(s["rt_iter"] * t["iters_per_unit"]), bottleneck(s)))
    w("")
    w("## Where the analysed blocks come from (cortex-a76 compile)")
    w("")
    w("Innermost loops found by the CFG of each N_NEON function (back edges, natural loops) and mapped to "
      "source lines by the `.loc` line info; a loop is taken when its instructions of the engine source lie "
      "in the anchor loop's lines (inlined Highway ops carry hwy/ops/*.h lines).")
    w("")
    for t in TARGETS:
        for c in compilers:
            info = found.get((c, "cortex-a76", t["key"]))
            if not info or "error" in info:
                w("- **%s**, %s: %s" % (t["label"], c, info.get("error") if info else "n/a"))
                continue
            main = os.path.join(root, "src", "engine", t["file"])
            own = sorted(ln for (fp, ln) in info["lines"] if os.path.realpath(fp) == os.path.realpath(main))
            other = {}
            for (fp, ln), n in info["lines"].items():
                if os.path.realpath(fp) != os.path.realpath(main):
                    other[os.path.basename(fp)] = other.get(os.path.basename(fp), 0) + n
            in_anchor = [ln for ln in own if info["arange"][0] <= ln <= info["arange"][1]]
            extra = ""
            if info["paths"] > 1:
                extra = "; %d paths through the loop, %d with a call (cold, left out), %s analysed" % (
                    info["paths"], info["cold"], "%d back to back" % info["used"] if info["used"] > 1 else "the longest")
            if info["iters"] > info["used"]:
                extra += "; the block holds %d source iterations (%s)" % (
                    info["iters"], "unrolled" if info["used"] == 1 else "paths back to back, unrolled")
            elif info["used"] > 1:
                extra += "; the block holds %d source iterations" % info["iters"]
            if info["unroll_note"]:
                extra += "; WARNING: " + info["unroll_note"]
            if info["others"]:
                extra += "; %d more loops map there (smaller, not shown)" % info["others"]
            w("- **%s**, %s: `%s`, %d instructions (%s)%s. Source loop %s:%d-%d; lines of the block: %s; "
              "instructions from other files: %s." % (
                  t["label"], c, info["sym"].split("(")[0], info["ninsn"], info["mix"], extra, t["file"],
                  info["arange"][0], info["arange"][1], ", ".join(str(x) for x in in_anchor) or "-",
                  ", ".join("%s %d" % kv for kv in sorted(other.items(), key=lambda kv: -kv[1])) or "-"))
    w("")
    text = "\n".join(out) + "\n"
    sys.stdout.write(text)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(text)
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    missing = [t["key"] for t in TARGETS for c in compilers
               if not results.get((c, t["key"], "A76")) or results[(c, t["key"], "A76")]["cycles"] == 0]
    if missing:
        sys.stderr.write("mca_report: no estimate for %s\n" % ", ".join(missing))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
