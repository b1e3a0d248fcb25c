#!/usr/bin/env python3
"""The share of the correction that lands on a character's tail (the shape
issue's Fox measure): bakes plain LBS and each configuration as OBJ frames,
u = final - plain LBS per vertex, and prints sum |u| on the vertices whose
largest-weight joint is named like --joints (default 'tail', any case) over
sum |u|, as the mean over the frames where plain LBS loses at least half the
clip's worst loss, and the worst frame's.

Python 3 standard library only. Usage:
  scripts/tools/tail_share.py INPUT.glb --animation Run [--volskin build/bin/volskin]
      [--joints REGEX] [--config="BAKE OPTIONS" ...] (each configuration one quoted string)
"""
import argparse
import csv
import json
import math
import os
import re
import shlex
import struct
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COMPONENT = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
DEFAULT_CONFIGS = ["--skinning lbs --correction smooth --bend off", "--skinning lbs --correction smooth",
                   "--skinning lbs --correction smooth --constraint region"]


def read_glb(path):
    data = open(path, "rb").read()
    length = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + length])
    return doc, data[28 + length:]


def accessor(doc, binary, index):
    a = doc["accessors"][index]
    view = doc["bufferViews"][a["bufferView"]]
    fmt = COMPONENT[a["componentType"]]
    n = WIDTH[a["type"]]
    size = struct.calcsize(fmt)
    stride = view.get("byteStride", size * n)
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    out = []
    for i in range(a["count"]):
        vals = struct.unpack_from("<%d%s" % (n, fmt), binary, start + i * stride)
        if a.get("normalized") and fmt in "BH":
            vals = tuple(v / (255.0 if fmt == "B" else 65535.0) for v in vals)
        out.append(vals)
    return out


def tail_vertices(path, pattern):
    """Per vertex of the skinned primitives, in file order: is its main joint a tail joint?"""
    doc, binary = read_glb(path)
    flags = []
    for node in doc["nodes"]:
        if "mesh" not in node or "skin" not in node:
            continue
        joints = doc["skins"][node["skin"]]["joints"]
        for prim in doc["meshes"][node["mesh"]]["primitives"]:
            js = accessor(doc, binary, prim["attributes"]["JOINTS_0"])
            ws = accessor(doc, binary, prim["attributes"]["WEIGHTS_0"])
            for j, w in zip(js, ws):
                main = joints[j[max(range(4), key=lambda k: w[k])]]
                flags.append(bool(re.search(pattern, doc["nodes"][main].get("name", ""), re.I)))
    return flags


def obj_frames(folder):
    frames = sorted(f for f in os.listdir(folder) if re.match(r"frame_\d+\.obj$", f))
    out = []
    for name in frames:
        with open(os.path.join(folder, name)) as f:
            out.append([tuple(map(float, line.split()[1:4])) for line in f if line.startswith("v ")])
    return out


def bake(volskin, path, clip, options, out):
    cmd = [volskin, "bake", path, "-o", out, "--force", "--format", "obj", "-q"] + options
    if clip:
        cmd += ["--animation", clip]
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "volume.csv")) as f:
        return obj_frames(out), list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("input")
    ap.add_argument("--animation")
    ap.add_argument("--volskin", default=os.path.join(ROOT, "build", "bin", "volskin"))
    ap.add_argument("--joints", default="tail")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "tail_share"))
    ap.add_argument("--config", action="append", dest="configs", help="bake options of one configuration")
    args = ap.parse_args()
    args.configs = args.configs or DEFAULT_CONFIGS
    tail = tail_vertices(args.input, args.joints)
    plain, rows = bake(args.volskin, args.input, args.animation, ["--skinning", "lbs", "--correction", "none"],
                       os.path.join(args.out, "plain"))
    if len(plain[0]) != len(tail):
        sys.exit("tail_share: %d OBJ vertices but %d skinned vertices in the file" % (len(plain[0]), len(tail)))
    losses = [-float(r["skinned_drift"]) for r in rows]
    lossy = [k for k, x in enumerate(losses) if x >= 0.5 * max(losses)]
    print("tail vertices: %d of %d; frames losing at least half the worst loss: %d" % (sum(tail), len(tail), len(lossy)))
    for i, config in enumerate(args.configs):
        frames, _ = bake(args.volskin, args.input, args.animation, shlex.split(config),
                         os.path.join(args.out, "config%d" % i))
        shares = []
        for k in lossy:
            u = [math.dist(p, q) for p, q in zip(frames[k], plain[k])]
            total = sum(u)
            shares.append(sum(x for x, t in zip(u, tail) if t) / total if total > 0 else math.nan)
        print("%-60s tail share: mean %.3f, worst %.3f" % (config, sum(shares) / len(shares), max(shares)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
