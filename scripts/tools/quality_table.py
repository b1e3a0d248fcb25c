#!/usr/bin/env python3
"""The shape table: bakes the bundled characters (and the Khronos ones in
../shared/assets when present) with every correction method and base skinning,
with `volskin bake --quality`, and prints one table per character:

  max |drift| (fast, and the exact check's); misplaced (the mean over the frames where
  plain LBS loses at least half the clip's worst loss); share, idle and roughness at the worst
  frame (the largest plain-LBS volume loss, the same frame for every row); tangential (the
  largest); inversions, new inversions against plain LBS and against the row's own base
  skinning (summed over the clip, frames before the last); self-intersections beyond plain
  LBS's in the same frame (the worst frame's excess); pop (worst, from frame 1), max |u| /
  diagonal, and ms per frame
  (a second bake at 300 fps, one thread, no quality measures, no exact check, no
  output: its wall time, loading and precomputes included, over its frame count).

Python 3 standard library only. Usage:
  scripts/tools/quality_table.py [--volskin build/bin/volskin] [--out DIR] [--quick] [--markdown FILE]
      [--only REGEX] [--configs REGEX] [--no-timing]
--quick bakes only the bundled characters with a few configurations. The real
characters come first: the default is judged on them.
"""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# (label, extra bake options). u is always measured against plain LBS.
LBS = ["--skinning", "lbs"]  # the corrections over glTF's own skinning
OFF, ON = ["--bend", "off"], ["--bend", "on"]
KEEP = ["--creases", "off"]  # the rows before --creases existed
NOC = ["--contact", "off"]  # the rows before --contact existed
CORRECTIONS = [
    ("LBS (no correction)", LBS + ["--correction", "none"]),
    ("axis, joint", LBS + ["--correction", "axis"]),
    ("axis, uniform", LBS + ["--correction", "axis", "--weighting", "uniform"]),
    ("normal, joint", LBS + ["--correction", "normal"]),
    ("normal, uniform", LBS + ["--correction", "normal", "--weighting", "uniform"]),
    ("smooth mu=1, part, no bend", LBS + OFF + KEEP + NOC + ["--correction", "smooth", "--mu", "1"]),
    ("smooth mu=10, part, no bend", LBS + OFF + KEEP + NOC + ["--correction", "smooth", "--mu", "10"]),
    ("smooth mu=10, part, bend", LBS + ON + KEEP + NOC + ["--correction", "smooth", "--mu", "10"]),
    ("smooth mu=100, part, bend", LBS + ON + KEEP + NOC + ["--correction", "smooth", "--mu", "100"]),
    ("smooth mu=10, region, no bend", LBS + OFF + KEEP + NOC + ["--correction", "smooth", "--mu", "10", "--constraint", "region"]),
    ("smooth mu=10, region, bend", LBS + ON + KEEP + NOC + ["--correction", "smooth", "--mu", "10", "--constraint", "region"]),
    ("smooth mu=100, region, bend", LBS + ON + KEEP + NOC + ["--correction", "smooth", "--mu", "100", "--constraint", "region"]),
    ("smooth mu=10, part, creases spared", LBS + OFF + NOC + ["--creases", "spare", "--correction", "smooth", "--mu", "10"]),
    ("smooth mu=10, region, creases spared", LBS + OFF + NOC + ["--creases", "spare", "--correction", "smooth", "--mu", "10",
                                                          "--constraint", "region"]),
    ("smooth mu=10, region, bend, creases spared", LBS + ON + NOC + ["--creases", "spare", "--correction", "smooth", "--mu",
                                                               "10", "--constraint", "region"]),
    ("smooth mu=10, part, creases spared, contact spared (default)", LBS + OFF + ["--creases", "spare", "--correction",
                                                                                 "smooth", "--mu", "10", "--contact", "spare"]),
    ("smooth mu=10, part, creases spared, contact plane", LBS + OFF + ["--creases", "spare", "--correction", "smooth",
                                                                       "--mu", "10", "--contact", "plane"]),
    ("smooth mu=10, region, creases spared, contact spared", LBS + OFF + ["--creases", "spare", "--correction", "smooth",
                                                                          "--mu", "10", "--constraint", "region", "--contact", "spare"]),
    ("smooth mu=10, region, creases spared, contact plane", LBS + OFF + ["--creases", "spare", "--correction", "smooth",
                                                                         "--mu", "10", "--constraint", "region", "--contact", "plane"]),
]
BASES = [
    ("DQS (no correction)", ["--skinning", "dqs", "--correction", "none"]),
    ("DQS + smooth mu=10, part, bend", ["--skinning", "dqs"] + ON + KEEP + NOC + ["--correction", "smooth", "--mu", "10"]),
    ("DQS + smooth mu=10, region, bend", ["--skinning", "dqs"] + ON + KEEP + NOC + ["--correction", "smooth", "--mu", "10", "--constraint", "region"]),
    ("CoR (no correction)", ["--skinning", "cor", "--correction", "none"]),
    ("CoR, Le & Hodgins' centres (no correction)", ["--skinning", "cor", "--cor-slide", "off", "--correction", "none"]),
    ("CoR + smooth mu=10, part, creases spared", ["--skinning", "cor", "--correction", "smooth", "--mu", "10"] + NOC),
    ("CoR + smooth mu=10, part, no bend (the old default)", ["--skinning", "cor", "--cor-slide", "off", "--correction",
                                                             "smooth", "--mu", "10"] + OFF + KEEP + NOC),
    ("CoR + smooth mu=10, region, bend", ["--skinning", "cor"] + ON + KEEP + NOC + ["--correction", "smooth", "--mu", "10", "--constraint", "region"]),
]
QUICK = [0, 1, 3, 6, 9, 12, 13, 15]  # indices into CORRECTIONS for --quick


def characters(quick):
    td = os.path.join(ROOT, "testdata")
    tubes = [("elbow", os.path.join(td, "elbow.gltf"), None), ("twist", os.path.join(td, "twist.glb"), None),
             ("arm", os.path.join(td, "arm.glb"), None), ("creature", os.path.join(td, "creature.gltf"), None)]
    shared = os.path.join(ROOT, "..", "shared", "assets")
    if quick:
        return tubes
    out = []  # the real characters first: the default is judged on them
    if os.path.isdir(shared):
        out += [("CesiumMan", os.path.join(shared, "CesiumMan", "glTF-Binary", "CesiumMan.glb"), None),
                ("RiggedFigure", os.path.join(shared, "RiggedFigure", "glTF-Binary", "RiggedFigure.glb"), None),
                ("RiggedSimple", os.path.join(shared, "RiggedSimple", "glTF-Binary", "RiggedSimple.glb"), None)]
        for clip in ("Survey", "Walk", "Run"):
            out.append(("Fox " + clip, os.path.join(shared, "Fox", "glTF-Binary", "Fox.glb"), clip))
    else:
        print("note: ../shared/assets is absent: bundled characters only", file=sys.stderr)
    return out + tubes


def number(s):
    return float(s) if s not in ("", None) else math.nan


def bake(volskin, path, clip, options, out, quality=True):
    """The bake's rows and its wall time in seconds (loading included)."""
    cmd = [volskin, "bake", path, "-o", out, "--force", "--format", "none"] + options
    if clip:
        cmd += ["--animation", clip]
    if quality:
        cmd += ["--quality"]
    else:
        cmd += ["--oracle", "off", "--threads", "1", "--fps", "300"]  # 10x the frames: a measurable time
    start = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if r.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))
    with open(os.path.join(out, "volume.csv")) as f:
        return list(csv.DictReader(f)), seconds


def worst(rows, key, pick):
    vals = [number(r[key]) for r in rows if r.get(key) not in ("", None)]
    vals = [v for v in vals if not math.isnan(v)]
    return pick(vals) if vals else math.nan


def worst_frame(rows):
    """Where plain skinning lost the most volume (rows of the plain LBS bake)."""
    losses = [abs(number(r["skinned_drift"])) for r in rows]
    return max(range(len(rows)), key=lambda i: -1 if math.isnan(losses[i]) else losses[i])


def lossy_frames(plain):
    """The frames where plain LBS loses at least half the clip's worst loss."""
    losses = [-number(r["skinned_drift"]) for r in plain]
    worst_loss = max([x for x in losses if not math.isnan(x)] + [0])
    return [i for i, x in enumerate(losses) if worst_loss > 0 and x >= 0.5 * worst_loss]


def mean(values):
    values = [v for v in values if not math.isnan(v)]
    return sum(values) / len(values) if values else math.nan


def summarise(rows, k, plain):
    before_last = rows[:-1] if len(rows) > 1 else rows
    lossy = lossy_frames(plain)
    at_worst = [rows[min(k, len(rows) - 1)]]
    return {
        "drift": worst(rows, "corrected_drift", lambda v: max(abs(x) for x in v)),
        "exact": worst(rows, "exact_drift", lambda v: max(abs(x) for x in v)),
        "share": worst(at_worst, "share", min),
        "idle": worst(at_worst, "idle", max),
        "rough": worst(at_worst, "roughness", max),
        "tang": worst(rows, "tangential", max),
        "inv": sum(number(r["inversions"]) for r in before_last),
        "newinv": sum(number(r["new_inversions"]) for r in before_last),
        "pop": worst(rows, "pop", max),
        "maxu": worst(rows, "max_displacement_ratio", max),
        "newbase": sum(number(r["new_inversions_base"]) for r in before_last),
        "misplaced": mean([number(rows[i]["misplaced"]) for i in lossy]),
        # Crossing triangle pairs beyond plain LBS's in the same frame (the worst frame's excess).
        "selfint": max(number(r["self_intersections"]) - number(p["self_intersections"]) for r, p in zip(rows, plain)),
    }


def fmt(x, kind):
    if isinstance(x, float) and math.isnan(x):
        return "-"
    if kind == "e":
        return "%.1e" % x
    if kind == "i":
        return "%d" % x
    if kind == "p":
        return "%.2f%%" % (100 * x)
    return "%.3f" % x


COLUMNS = [("max drift", "drift", "e"), ("exact", "exact", "e"), ("misplaced", "misplaced", "f"),
           ("share", "share", "f"), ("idle", "idle", "f"), ("rough", "rough", "f"), ("tang", "tang", "f"),
           ("inv", "inv", "i"), ("new inv", "newinv", "i"), ("new inv (base)", "newbase", "i"),
           ("self-int > LBS", "selfint", "i"), ("pop", "pop", "p"), ("max u", "maxu", "p"), ("ms/frame", "ms", "f")]


def table(name, results):
    lines = ["### " + name, "", "| method | " + " | ".join(c[0] for c in COLUMNS) + " |",
             "|---|" + "---|" * len(COLUMNS)]
    for label, s in results:
        lines.append("| %s | %s |" % (label, " | ".join(fmt(s[k], kind) for _, k, kind in COLUMNS)))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--volskin", default=os.path.join(ROOT, "build", "bin", "volskin"))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "quality_table"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--markdown", help="also write the tables to this file")
    ap.add_argument("--only", help="characters whose name matches this regular expression")
    ap.add_argument("--configs", help="configurations whose label matches this regular expression "
                    "(plain LBS, the first, is always baked: the others are measured against it)")
    ap.add_argument("--no-timing", action="store_true", help="leave out the ms/frame bakes")
    args = ap.parse_args()
    configs = [CORRECTIONS[i] for i in QUICK] if args.quick else CORRECTIONS + BASES
    if args.configs:
        configs = configs[:1] + [c for c in configs[1:] if re.search(args.configs, c[0])]
    text = []
    for name, path, clip in characters(args.quick):
        if args.only and not re.search(args.only, name):
            continue
        results = []
        k = plain = None  # the worst frame of plain LBS (the first configuration), for every row
        for label, options in configs:
            out = os.path.join(args.out, name.replace(" ", "_"),
                               re.sub(r"[^A-Za-z0-9_.-]", "", label.replace(" ", "_")))
            rows, _ = bake(args.volskin, path, clip, options, out)
            if k is None:
                k, plain = worst_frame(rows), rows
            s = summarise(rows, k, plain)
            s["ms"] = math.nan
            if not args.no_timing:
                timed, seconds = bake(args.volskin, path, clip, options, out + "_timing", quality=False)
                s["ms"] = 1000 * seconds / max(1, len(timed))
            results.append((label, s))
        t = table(name, results)
        print(t, flush=True)
        text.append(t)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write("\n".join(text))
    return 0


if __name__ == "__main__":
    sys.exit(main())
