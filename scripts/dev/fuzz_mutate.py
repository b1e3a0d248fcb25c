#!/usr/bin/env python3
"""Structure-aware mutation fuzzer for the volskin command line (Python 3 standard library only).

Each case takes a seed character (testdata/ and ../shared/assets), applies one or more mutations that
know glTF's structure (JSON field replacements, accessor / bufferView / sparse / TRS / animation-key /
uri edits, binary buffer edits, GLB chunk and byte flips), runs `volskin bake` (format cycling
obj/glb/rig/none) and sometimes `volskin info`, and checks what every run must satisfy:

  * the exit code is 0 or 2 (130 only after a signal we sent), no death by a signal, no timeout;
  * on exit 2 the message names the input file (path or basename) and is short (< --max-message);
  * on exit 0 the outputs parse back (OBJ v lines: 3 finite numbers; glb: a valid container whose
    JSON parses with no NaN/Infinity and whose float accessors are finite; volume.csv: the right
    header, no nan/inf text, one row per frame file);
  * no temporary file (".*.tmp*") is left in the output folder (except after kill -9);
  * on exit 2 or 130 no frame file is left after a gap (a partial bake is a prefix), and on exit 2
    none at all unless it was a write failure;
  * the input files are unchanged (hash before and after).

Besides the mutation cases there are signal cases (SIGTERM / SIGINT after a random delay, including
during loading; kill -9), a concurrency case (two bakes into one folder), write-failure cases
(RLIMIT_FSIZE, a stand-in for a full disk), resource cases (non-regular inputs, a huge file, small
files that explode), `volskin diff` cases (malformed OBJ / CSV / glb frames), and farm cases: a plan's
manifest tampered with, a chunk file damaged before the merge, a merged VAT folder tampered with before
`diff` (exit 0 or 2, never 75 for these; nothing written outside the farm; a refused merge moves nothing).

A case is a pure function of (--seed, case index), so `--seed S --case I` replays one case.
Failures are saved under OUT/failures/<class>/ with the command line and the reason.

  scripts/dev/fuzz_mutate.py [--cases N] [--seconds S] [--seed S] [--jobs J] [--volskin PATH] [--out DIR]
  scripts/dev/fuzz_mutate.py --seed S --case I [--only KIND] --keep   # replay one case, keep its folder
  scripts/dev/fuzz_mutate.py --replay tests/fuzz_cases                # the committed reproducers
CI (.ci/run, a few minutes on 2 cores): the reproducers, then
  scripts/dev/fuzz_mutate.py --cases 300 --seconds 240 --jobs 2 --no-diff --seed "${VOLSKIN_FUZZ_SEED:-ci}"
Exit code: 0 no failure, 1 failures found, 2 trouble (no volskin, no seeds, bad arguments).
"""
import argparse
import array
import base64
import concurrent.futures
import hashlib
import json
import math
import os
import random
import re
import resource
import shutil
import signal
import stat
import struct
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

GLB_MAGIC = b"glTF"
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942
REPORT_HEADER = ("frame,time,rest_volume,target_volume,skinned_volume,corrected_volume,skinned_drift,"
                 "corrected_drift,exact_volume,exact_drift,max_displacement,rms_displacement,exact_method")
EXACT_METHODS = ("", "fast", "fast+cgal", "cgal")
FORMATS = ["obj", "glb", "rig", "none"]
COMPONENT_SIZE = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
COMPONENT_FMT = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
TYPE_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
SMALL_INPUT = 1 << 20  # inputs below this size must not take gigabytes or many seconds


# ----------------------------------------------------------------------------------------------
# glTF containers


def parse_glb(data):
    """Returns (json_bytes, bin_bytes or None); raises ValueError on a malformed container."""
    if len(data) < 20 or data[:4] != GLB_MAGIC:
        raise ValueError("not a GLB (magic)")
    version, length = struct.unpack_from("<II", data, 4)
    if version != 2:
        raise ValueError("GLB version %d" % version)
    if length != len(data):
        raise ValueError("GLB length field %d, file has %d bytes" % (length, len(data)))
    pos, chunks = 12, []
    while pos < len(data):
        if pos + 8 > len(data):
            raise ValueError("truncated chunk header at %d" % pos)
        clen, ctype = struct.unpack_from("<II", data, pos)
        if clen % 4 or pos + 8 + clen > len(data):
            raise ValueError("chunk at %d: length %d (file %d bytes)" % (pos, clen, len(data)))
        chunks.append((ctype, data[pos + 8:pos + 8 + clen]))
        pos += 8 + clen
    if not chunks or chunks[0][0] != CHUNK_JSON:
        raise ValueError("first chunk is not JSON")
    bin_chunk = None
    if len(chunks) > 1:
        if chunks[1][0] != CHUNK_BIN:
            raise ValueError("second chunk is not BIN")
        bin_chunk = chunks[1][1]
    return chunks[0][1], bin_chunk


def build_glb(json_bytes, bin_bytes):
    json_bytes = json_bytes + b" " * (-len(json_bytes) % 4)
    out = bytearray(GLB_MAGIC + struct.pack("<II", 2, 0))
    out += struct.pack("<II", len(json_bytes), CHUNK_JSON) + json_bytes
    if bin_bytes is not None:
        bin_bytes = bytes(bin_bytes) + b"\0" * (-len(bin_bytes) % 4)
        out += struct.pack("<II", len(bin_bytes), CHUNK_BIN) + bin_bytes
    struct.pack_into("<I", out, 8, len(out))
    return bytes(out)


def strict_json(text):
    """json.loads that refuses NaN / Infinity (Python's json accepts them by default)."""
    def bad_constant(name):
        raise ValueError("JSON contains " + name)
    return json.loads(text, parse_constant=bad_constant)


def external_uri(uri):
    return isinstance(uri, str) and uri and not uri.startswith("data:")


class Raw:
    """A JSON value written as raw text (1e309, NaN, deep nesting ...)."""
    def __init__(self, text):
        self.text = text

    def __repr__(self):
        return "Raw(%s)" % (self.text if len(self.text) < 40 else self.text[:20] + "...(%d chars)" % len(self.text))


class Doc:
    """A seed character in editable form: the JSON tree, its binary buffers, its side files."""

    def __init__(self, seed_path):
        self.seed_path = seed_path
        self.name = os.path.basename(seed_path)
        self.kind = "glb" if seed_path.lower().endswith(".glb") else "gltf"
        self.seed_dir = os.path.dirname(seed_path)
        with open(seed_path, "rb") as f:
            data = f.read()
        if self.kind == "glb":
            jb, self.glb_bin = parse_glb(data)
            self.json = json.loads(jb.decode("utf-8"))
        else:
            self.glb_bin = None
            self.json = json.loads(data.decode("utf-8"))
        self.side = {}        # relative name -> bytes, written next to the main file
        self.special = []     # (relative name, "dir" | "fifo" | "symlink:TARGET")
        self.buffers = {}     # buffer index -> bytearray, for the buffers we could load
        self.buffer_src = {}  # buffer index -> "glb" | "data" | uri
        self.dirty = set()
        for key in ("buffers", "images"):
            for i, b in enumerate(self.json.get(key, [])):
                uri = b.get("uri") if isinstance(b, dict) else None
                if external_uri(uri):
                    rel = uri_to_rel(uri)
                    src = os.path.join(self.seed_dir, rel) if rel else None
                    if src and os.path.isfile(src):
                        with open(src, "rb") as f:
                            self.side[rel] = f.read()
                        if key == "buffers":
                            self.buffers[i] = bytearray(self.side[rel])
                            self.buffer_src[i] = rel
                elif key == "buffers" and isinstance(uri, str) and uri.startswith("data:"):
                    comma = uri.find(",")
                    try:
                        self.buffers[i] = bytearray(base64.b64decode(uri[comma + 1:]))
                        self.buffer_src[i] = "data"
                    except ValueError:
                        pass
                elif key == "buffers" and uri is None and i == 0 and self.glb_bin is not None:
                    self.buffers[i] = bytearray(self.glb_bin)
                    self.buffer_src[i] = "glb"
        self.raw = {}
        self.post = []        # byte-level edits applied after serialisation: f(bytes, rng) -> bytes
        self.post_rng = None
        self.notes = []       # what was done, for the reproducer

    # -- raw JSON values
    def raw_value(self, text):
        key = "\u0001raw%d\u0001" % len(self.raw)
        self.raw[key] = text
        return key

    def to_json_text(self):
        text = json.dumps(self.json, separators=(",", ":"), ensure_ascii=True, allow_nan=False,
                          default=lambda o: self.raw_value(o.text) if isinstance(o, Raw) else None)
        for key, raw in self.raw.items():
            text = text.replace(json.dumps(key), raw)
        return text

    def serialise(self):
        """Returns the bytes of the main file and fills self.side with the (possibly edited) side files."""
        for i in sorted(self.dirty):
            src = self.buffer_src.get(i)
            if src == "data":
                b = self.json["buffers"][i]
                if isinstance(b, dict) and isinstance(b.get("uri"), str) and b["uri"].startswith("data:"):
                    b["uri"] = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.buffers[i])).decode()
            elif src == "glb":
                self.glb_bin = bytes(self.buffers[i])
            elif src:
                self.side[src] = bytes(self.buffers[i])
        text = self.to_json_text().encode("utf-8")
        data = build_glb(text, self.glb_bin) if self.kind == "glb" else text
        for edit in self.post:
            data = edit(data, self.post_rng)
        return data


def uri_to_rel(uri):
    from urllib.parse import unquote
    rel = os.path.normpath(unquote(uri))
    if rel.startswith("..") or os.path.isabs(rel):
        return None
    return rel


# ----------------------------------------------------------------------------------------------
# Interesting values and JSON tree helpers

HUGE_ARRAY_LEN = 100000


def interesting_value(rng):
    choices = [
        0, -1, 1, 2, 3, 4, 255, 256, 65535, 65536, 2 ** 25, 2 ** 31 - 1, 2 ** 31, 2 ** 32, 2 ** 32 + 1, 2 ** 53,
        2 ** 63, 2 ** 64, -2 ** 31, 1e39, -3.4e38, 3.4e38, 1e308, -1e308, 1e-45, 0.5, -0.5,
        Raw("1e309"), Raw("-1e309"), Raw("NaN"), Raw("Infinity"), Raw("-Infinity"), Raw("-0"), Raw("1e-400"),
        Raw("123456789012345678901234567890"),
        "NaN", "nan", "inf", "-Infinity", "", "0", "1e309", "\u0000", "\ud800",
        [], {}, None, True, False, [0], [None], {"": 0},
        "huge-array", "deep", "long-string",
    ]
    v = rng.choice(choices)
    if v == "huge-array":
        return [rng.choice([0, 1, -1, 1e39])] * rng.choice([1000, HUGE_ARRAY_LEN])
    if v == "deep":
        n = rng.choice([100, 1000, 10000, 100000])
        return Raw("[" * n + "]" * n) if rng.random() < 0.5 else Raw('{"a":' * n + "0" + "}" * n)
    if v == "long-string":
        return "A" * rng.choice([1000, 100000, 1000000])
    return v


def all_paths(node, path=()):
    yield path
    if isinstance(node, dict):
        for k, v in node.items():
            yield from all_paths(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from all_paths(v, path + (i,))


def get_at(root, path):
    for p in path:
        root = root[p]
    return root


def set_at(root, path, value):
    get_at(root, path[:-1])[path[-1]] = value


def path_text(path):
    return "".join("[%d]" % p if isinstance(p, int) else ("." + p if p else "[\"\"]") for p in path).lstrip(".")


def int_near(rng, n):
    base = n if isinstance(n, int) else 0
    return rng.choice([0, 1, -1, base + 1, base - 1, base * 2, base + 4096, 2 ** 25, 2 ** 26, 2 ** 31 - 1,
                       2 ** 31, 2 ** 32, 2 ** 32 + base, 2 ** 53, 1.5, "8"])


# ----------------------------------------------------------------------------------------------
# Binary view of an accessor (for mutations that edit buffer data)


def accessor_layout(doc, ai):
    """(buffer index, [byte offset of element i], component type, components) or None when the JSON
    does not describe readable data for accessor ai."""
    j = doc.json
    try:
        acc = j["accessors"][ai]
        bv = j["bufferViews"][acc["bufferView"]]
        bi = bv["buffer"]
        if bi not in doc.buffers:
            return None
        ct, nc = acc["componentType"], TYPE_COMPONENTS[acc["type"]]
        csize = COMPONENT_SIZE[ct]
        elem = csize * nc
        stride = bv.get("byteStride") or elem
        start = bv.get("byteOffset", 0) + acc.get("byteOffset", 0)
        count = acc["count"]
        if count <= 0 or start + (count - 1) * stride + elem > bv.get("byteOffset", 0) + bv["byteLength"]:
            return None
        if start + (count - 1) * stride + elem > len(doc.buffers[bi]):
            return None
        return bi, [start + i * stride for i in range(count)], ct, nc
    except (KeyError, IndexError, TypeError):
        return None


def read_floats(doc, ai):
    lay = accessor_layout(doc, ai)
    if not lay or lay[2] != 5126:
        return None
    bi, offs, _, nc = lay
    buf = doc.buffers[bi]
    return [list(struct.unpack_from("<%df" % nc, buf, o)) for o in offs]


def write_floats(doc, ai, rows):
    bi, offs, _, nc = accessor_layout(doc, ai)
    buf = doc.buffers[bi]
    for o, row in zip(offs, rows):
        packed = struct.pack("<%df" % nc, *[clamp_f32(x) for x in row])
        buf[o:o + 4 * nc] = packed
    doc.dirty.add(bi)


def clamp_f32(x):
    """float32 cannot hold 1e39: beyond its range the value becomes +-inf, as a writer would store it."""
    if math.isfinite(x) and abs(x) > 3.4028234663852886e38:
        return math.copysign(math.inf, x)
    return x


def accessor_uses(doc):
    """{usage: [accessor indices]} from meshes, skins and animations."""
    j, uses = doc.json, {}

    def add(k, a):
        if isinstance(a, int):
            uses.setdefault(k, []).append(a)
    for m in j.get("meshes", []):
        for p in m.get("primitives", []) if isinstance(m, dict) else []:
            for name, a in (p.get("attributes") or {}).items():
                add(name.split("_")[0] if name.startswith(("JOINTS", "WEIGHTS")) else name, a)
            add("indices", p.get("indices"))
            for t in p.get("targets", []) or []:
                for name, a in t.items():
                    add("target_" + name, a)
    for s in j.get("skins", []):
        add("ibm", s.get("inverseBindMatrices"))
    for an in j.get("animations", []):
        for s in an.get("samplers", []):
            add("time", s.get("input"))
            add("output", s.get("output"))
    return uses


# ----------------------------------------------------------------------------------------------
# Mutations: f(doc, rng) -> description, or None when it does not apply to this document


def m_replace_node(doc, rng):
    paths = [p for p in all_paths(doc.json) if p]
    p = rng.choice(paths)
    v = interesting_value(rng)
    set_at(doc.json, p, v)
    return "replace %s with %r" % (path_text(p), v if not isinstance(v, (list, str)) or len(v) < 20 else
                                   "%s of %d" % (type(v).__name__, len(v)))


def m_delete_key(doc, rng):
    paths = [p for p in all_paths(doc.json) if p and isinstance(p[-1], str)]
    if not paths:
        return None
    p = rng.choice(paths)
    del get_at(doc.json, p[:-1])[p[-1]]
    return "delete %s" % path_text(p)


def m_duplicate_element(doc, rng):
    paths = [p for p in all_paths(doc.json) if p and isinstance(p[-1], int)]
    if not paths:
        return None
    p = rng.choice(paths)
    lst = get_at(doc.json, p[:-1])
    lst.insert(p[-1], json.loads(json.dumps(lst[p[-1]], default=lambda o: None)))
    return "duplicate %s" % path_text(p)


def m_swap_indices(doc, rng):
    paths = [p for p in all_paths(doc.json) if p and isinstance(get_at(doc.json, p), int)
             and not isinstance(get_at(doc.json, p), bool)]
    if len(paths) < 2:
        return None
    a, b = rng.sample(paths, 2)
    va, vb = get_at(doc.json, a), get_at(doc.json, b)
    set_at(doc.json, a, vb)
    set_at(doc.json, b, va)
    return "swap %s=%s and %s=%s" % (path_text(a), va, path_text(b), vb)


def pick(doc, rng, key):
    lst = doc.json.get(key)
    if not isinstance(lst, list) or not lst:
        return None, None
    i = rng.randrange(len(lst))
    return i, lst[i] if isinstance(lst[i], dict) else None


def m_accessor_field(doc, rng):
    i, acc = pick(doc, rng, "accessors")
    if acc is None:
        return None
    field = rng.choice(["count", "count", "byteOffset", "componentType", "type", "normalized", "min", "max",
                        "bufferView", "bufferView"])
    if field == "count":
        v = int_near(rng, acc.get("count", 0))
    elif field == "byteOffset":
        v = rng.choice([1, 2, 3, 4, -4, 2 ** 31, 2 ** 32, 65536, acc.get("byteOffset", 0) + 4])
    elif field == "componentType":
        v = rng.choice([5120, 5121, 5122, 5123, 5124, 5125, 5126, 5130, 0, -1])
    elif field == "type":
        v = rng.choice(["SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4", "vec3", "", 3])
    elif field == "normalized":
        v = rng.choice([True, False, 1])
    elif field in ("min", "max"):
        v = rng.choice([[], [Raw("NaN")], [1e39, 1e39, 1e39], [0], "x"])
    else:
        if rng.random() < 0.5:
            acc.pop("bufferView", None)
            return "delete accessors[%d].bufferView" % i
        v = int_near(rng, acc.get("bufferView", 0))
    acc[field] = v
    return "accessors[%d].%s = %r" % (i, field, v)


def m_bufferview_field(doc, rng):
    i, bv = pick(doc, rng, "bufferViews")
    if bv is None:
        return None
    field = rng.choice(["byteLength", "byteLength", "byteOffset", "byteOffset", "byteStride", "byteStride",
                        "buffer", "target"])
    if field == "byteStride":
        v = rng.choice([0, 1, 2, 3, 4, 5, 6, 8, 12, 252, 253, 256, -4, 2 ** 31])
    elif field == "target":
        v = rng.choice([34962, 34963, 0, 1])
    else:
        v = int_near(rng, bv.get(field, 0))
    bv[field] = v
    return "bufferViews[%d].%s = %r" % (i, field, v)


def m_buffer_field(doc, rng):
    i, b = pick(doc, rng, "buffers")
    if b is None:
        return None
    v = int_near(rng, b.get("byteLength", 0))
    if rng.random() < 0.3:
        v = 0
    b["byteLength"] = v
    return "buffers[%d].byteLength = %r" % (i, v)


def m_sparse(doc, rng):
    accs = [(i, a) for i, a in enumerate(doc.json.get("accessors", [])) if isinstance(a, dict)]
    sparse = [(i, a) for i, a in accs if isinstance(a.get("sparse"), dict)]
    if sparse and rng.random() < 0.7:
        i, a = rng.choice(sparse)
        sp = a["sparse"]
        what = rng.choice(["count", "count", "acc_count", "indices_ct", "indices_off", "values_off", "both_max"])
        if what == "count":
            sp["count"] = int_near(rng, sp.get("count", 0))
            return "accessors[%d].sparse.count = %r" % (i, sp["count"])
        if what == "acc_count":
            a["count"] = rng.choice([2 ** 25, 2 ** 26, 2 ** 26 + 1, 2 ** 31, sp.get("count", 1)])
            return "accessors[%d].count = %r (sparse)" % (i, a["count"])
        if what == "both_max":
            n = rng.choice([2 ** 24, 2 ** 25, 2 ** 26])
            a["count"] = n
            sp["count"] = n
            return "accessors[%d].count = sparse.count = %d" % (i, n)
        if what == "indices_ct":
            sp.setdefault("indices", {})["componentType"] = rng.choice([5120, 5121, 5123, 5125, 5126, 0])
            return "accessors[%d].sparse.indices.componentType = %r" % (i, sp["indices"]["componentType"])
        key = "indices" if what == "indices_off" else "values"
        sp.setdefault(key, {})["byteOffset"] = rng.choice([1, 3, -1, 2 ** 31, 65536])
        return "accessors[%d].sparse.%s.byteOffset = %r" % (i, key, sp[key]["byteOffset"])
    if not accs:
        return None
    i, a = rng.choice(accs)
    bvs = len(doc.json.get("bufferViews", []))
    a["sparse"] = {"count": rng.choice([1, a.get("count", 1) if isinstance(a.get("count"), int) else 1, 2 ** 20]),
                   "indices": {"bufferView": rng.randrange(max(bvs, 1)), "componentType": rng.choice([5121, 5123, 5125])},
                   "values": {"bufferView": rng.randrange(max(bvs, 1))}}
    return "add sparse to accessors[%d]: %r" % (i, a["sparse"])


def m_node_trs(doc, rng):
    i, n = pick(doc, rng, "nodes")
    if n is None:
        return None
    what = rng.choice(["translation", "scale", "rotation", "matrix"])
    if what == "translation":
        v = rng.choice([[1e39, 0, 0], [1e308, 1e308, 1e308], [1e20, 0, 0], [-3.4e38, 3.4e38, 0], [Raw("1e309"), 0, 0],
                        [0, 0], [1e154, 1e154, 1e154]])
    elif what == "scale":
        v = rng.choice([[1e300, 1e300, 1e300], [1e308, 1e308, 1e308], [1e-300, 1e-300, 1e-300], [0, 0, 0], [-1, 1, 1],
                        [1e39, 1, 1], [1e100, 1e100, 1e100], [1e-200, 1, 1]])
    elif what == "rotation":
        v = rng.choice([[0, 0, 0, 0], [1e300, 0, 0, 1], [1e-300, 0, 0, 0], [0, 0, 0, 1e308], [Raw("NaN"), 0, 0, 1]])
    else:
        s = rng.choice([1e300, 1e-300, 0, 1e39, 1e154])
        v = [s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0, 0, 0, 0, 1]
        if rng.random() < 0.3:
            v[12] = 1e308
    n[what] = v
    return "nodes[%d].%s = %r" % (i, what, v)


def m_skin(doc, rng):
    i, s = pick(doc, rng, "skins")
    if s is None:
        return None
    what = rng.choice(["joints_dup", "joints_empty", "joints_big", "ibm", "skeleton"])
    if what == "joints_dup" and s.get("joints"):
        s["joints"] = s["joints"] + [s["joints"][0]]
    elif what == "joints_empty":
        s["joints"] = []
    elif what == "joints_big":
        s["joints"] = list(range(rng.choice([300, 4096, 65536])))
    elif what == "ibm":
        s["inverseBindMatrices"] = int_near(rng, s.get("inverseBindMatrices", 0))
    else:
        s["skeleton"] = int_near(rng, 0)
    return "skins[%d] %s" % (i, what)


def m_instances(doc, rng):
    """Many nodes sharing the skinned mesh: each instance is skinned and copied."""
    nodes = doc.json.get("nodes", [])
    skinned = [n for n in nodes if isinstance(n, dict) and "mesh" in n and "skin" in n]
    if not skinned:
        return None
    k = rng.choice([64, 512, 4095])
    base = dict(skinned[0])
    start = len(nodes)
    nodes.extend(dict(base) for _ in range(k))
    scenes = doc.json.get("scenes")
    if isinstance(scenes, list) and scenes and isinstance(scenes[0], dict):
        scenes[0].setdefault("nodes", []).extend(range(start, start + k))
    return "instance the skinned mesh %d more times" % k


def m_anim_times(doc, rng):
    times = accessor_uses(doc).get("time", [])
    rng.shuffle(times)
    for ai in times:
        vals = read_floats(doc, ai)
        if not vals:
            continue
        what = rng.choice(["reverse", "equal", "scale1e30", "nan", "inf", "negative", "frames1e6", "frames1e6",
                           "denormal", "huge_start"])
        t = [r[0] for r in vals]
        if what == "reverse":
            t = t[::-1]
        elif what == "equal":
            t = [t[0]] * len(t)
        elif what == "scale1e30":
            t = [x * 1e30 for x in t]
        elif what == "nan":
            t[rng.randrange(len(t))] = math.nan
        elif what == "inf":
            t[-1] = math.inf
        elif what == "negative":
            t = [x - 1000 for x in t]
        elif what == "frames1e6":  # ~10^6 frames at 30 fps
            n = len(t)
            t = [33333.0 * k / max(n - 1, 1) for k in range(n)]
        elif what == "denormal":
            t = [x * 1e-42 for x in t]
        else:
            t = [x + 1e7 for x in t]
        write_floats(doc, ai, [[x] for x in t])
        acc = doc.json["accessors"][ai]
        if rng.random() < 0.8 and all(math.isfinite(x) for x in t):  # keep min/max consistent most of the time
            acc["min"], acc["max"] = [min(t)], [max(t)]
        return "animation times accessors[%d]: %s" % (ai, what)
    return None


def m_float_data(doc, rng):
    """Poison float data of positions, weights, inverse bind matrices, animation outputs or morph targets."""
    uses = accessor_uses(doc)
    kinds = [k for k in ("POSITION", "WEIGHTS", "ibm", "output", "target_POSITION", "NORMAL") if uses.get(k)]
    if not kinds:
        return None
    kind = rng.choice(kinds)
    ai = rng.choice(uses[kind])
    vals = read_floats(doc, ai)
    if not vals:
        return None
    what = rng.choice(["nan", "inf", "huge", "scale_all", "zero_all", "negative", "f32max"])
    r = rng.randrange(len(vals))
    c = rng.randrange(len(vals[0]))
    if what == "nan":
        vals[r][c] = math.nan
    elif what == "inf":
        vals[r][c] = -math.inf
    elif what == "huge":
        vals[r][c] = rng.choice([1e30, 3e38, 1e20])
    elif what == "scale_all":
        s = rng.choice([1e15, 1e19, 1e30, 1e-30])
        vals = [[x * s for x in row] for row in vals]
    elif what == "zero_all":
        vals = [[0.0] * len(row) for row in vals]
    elif what == "negative":
        vals[r][c] = -abs(vals[r][c]) - 1
    else:
        vals = [[3.4e38 if x > 0 else -3.4e38 if x < 0 else 0.0 for x in row] for row in vals]
    write_floats(doc, ai, vals)
    return "%s data accessors[%d]: %s" % (kind, ai, what)


def m_index_data(doc, rng):
    uses = accessor_uses(doc)
    cand = uses.get("indices", []) + uses.get("JOINTS", [])
    rng.shuffle(cand)
    for ai in cand:
        lay = accessor_layout(doc, ai)
        if not lay or lay[2] == 5126:
            continue
        bi, offs, ct, nc = lay
        o = rng.choice(offs) + COMPONENT_SIZE[ct] * rng.randrange(nc)
        maxv = {1: 255, 2: 65535, 4: 2 ** 32 - 1}[COMPONENT_SIZE[ct]]
        v = rng.choice([maxv, maxv - 1, 0, 1 << (8 * COMPONENT_SIZE[ct] - 1)])
        struct.pack_into("<" + COMPONENT_FMT[ct], doc.buffers[bi], o, v)
        doc.dirty.add(bi)
        return "integer data accessors[%d] byte %d = %d" % (ai, o, v)
    return None


def m_uri(doc, rng):
    cands = [("buffers", i) for i, b in enumerate(doc.json.get("buffers", [])) if isinstance(b, dict)]
    cands += [("images", i) for i, b in enumerate(doc.json.get("images", [])) if isinstance(b, dict) and "uri" in b]
    if not cands:
        return None
    key, i = rng.choice(cands)
    what = rng.choice([".", "/dev/zero", "/", "dir", "fifo", "zero_link", "missing", "escape", "long", "empty",
                       "file_url", "percent", "self"])
    b = doc.json[key][i]
    if what == "dir":
        doc.special.append(("subdir.bin", "dir"))
        b["uri"] = "subdir.bin"
    elif what == "fifo":
        doc.special.append(("pipe.bin", "fifo"))
        b["uri"] = "pipe.bin"
    elif what == "zero_link":
        doc.special.append(("zero.bin", "symlink:/dev/zero"))
        b["uri"] = "zero.bin"
    elif what == "missing":
        b["uri"] = "does_not_exist.bin"
    elif what == "escape":
        b["uri"] = "../" * 12 + "etc/hostname"
    elif what == "long":
        b["uri"] = "x" * 5000 + ".bin"
    elif what == "empty":
        b["uri"] = ""
    elif what == "file_url":
        b["uri"] = "file:///dev/zero"
    elif what == "percent":
        b["uri"] = "%2e%2e%2f%00.bin"
    elif what == "self":
        b["uri"] = doc.name
    else:
        b["uri"] = what
    return "%s[%d].uri = %r" % (key, i, b["uri"][:40])


def m_data_uri(doc, rng):
    cands = [i for i, b in enumerate(doc.json.get("buffers", []))
             if isinstance(b, dict) and isinstance(b.get("uri"), str) and b["uri"].startswith("data:")]
    if not cands:
        return None
    i = rng.choice(cands)
    b = doc.json["buffers"][i]
    comma = b["uri"].find(",")
    head, payload = b["uri"][:comma + 1], b["uri"][comma + 1:]
    what = rng.choice(["short", "long", "bad_chars", "mime", "no_base64", "length_plus", "length_minus", "odd_pad"])
    if what == "short":
        payload = payload[:rng.randrange(len(payload) + 1) // 4 * 4]
    elif what == "long":
        payload += base64.b64encode(b"\x00" * rng.choice([4, 4096])).decode()
    elif what == "bad_chars":
        k = rng.randrange(len(payload) + 1)
        payload = payload[:k] + rng.choice(["!!!!", "====", "\u00e9", " "]) + payload[k:]
    elif what == "mime":
        head = rng.choice(["data:image/png;base64,", "data:;base64,", "data:text/plain;base64,"])
    elif what == "no_base64":
        head = "data:application/octet-stream,"
    elif what == "length_plus":
        b["byteLength"] = b.get("byteLength", 0) + rng.choice([1, 4, 2 ** 31])
    elif what == "length_minus":
        b["byteLength"] = max(0, b.get("byteLength", 0) - rng.choice([1, 4, 100]))
    else:
        payload = payload.rstrip("=")[:-1]
    b["uri"] = head + payload
    doc.buffer_src.pop(i, None)  # the edited text must survive serialisation
    doc.buffers.pop(i, None)
    return "buffers[%d] data uri: %s" % (i, what)


def m_bin_file(doc, rng):
    """Truncate, flip or extend an external .bin next to the file."""
    bins = [(i, src) for i, src in doc.buffer_src.items() if src not in ("data", "glb")]
    if not bins:
        return None
    i, src = rng.choice(bins)
    data = bytearray(doc.buffers[i])
    what = rng.choice(["truncate", "flip", "append", "empty"])
    if what == "truncate":
        data = data[:rng.randrange(len(data) + 1)]
    elif what == "flip":
        for _ in range(rng.choice([1, 8, 64])):
            if data:
                data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
    elif what == "append":
        data += bytes(rng.randrange(256) for _ in range(rng.choice([1, 100])))
    else:
        data = bytearray()
    doc.buffers[i] = data
    doc.buffer_src.pop(i)
    doc.side[src] = bytes(data)
    return "%s: %s to %d bytes" % (src, what, len(data))


def m_animation_struct(doc, rng):
    i, an = pick(doc, rng, "animations")
    if an is None:
        return None
    what = rng.choice(["interp", "target_path", "target_node", "sampler_index", "no_channels", "dup_channel"])
    chans = an.get("channels", [])
    samps = an.get("samplers", [])
    if what == "interp" and samps:
        s = rng.choice(samps)
        s["interpolation"] = rng.choice(["LINEAR", "STEP", "CUBICSPLINE", "linear", "", 7])
    elif what == "target_path" and chans:
        rng.choice(chans).setdefault("target", {})["path"] = rng.choice(
            ["translation", "rotation", "scale", "weights", "pointer", "", 3])
    elif what == "target_node" and chans:
        rng.choice(chans).setdefault("target", {})["node"] = int_near(rng, 0)
    elif what == "sampler_index" and chans:
        rng.choice(chans)["sampler"] = int_near(rng, 0)
    elif what == "no_channels":
        an["channels"] = []
    elif chans:
        chans.append(json.loads(json.dumps(chans[0], default=lambda o: None)))
    else:
        return None
    return "animations[%d] %s" % (i, what)


def m_extras_deep(doc, rng):
    """Deeply nested extras / extensions: tinygltf converts them recursively."""
    n = rng.choice([1000, 10000, 100000])
    target = rng.choice([doc.json, doc.json.get("asset", {})] + [x for x in doc.json.get("nodes", [])[:3]])
    if not isinstance(target, dict):
        return None
    key = rng.choice(["extras", "extensions"])
    target[key] = Raw('{"a":' + "[" * n + "]" * n + "}")
    return "%s with nesting depth %d" % (key, n)


def m_extensions(doc, rng):
    ext = rng.choice(["KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_mesh_quantization",
                      "KHR_materials_unlit", "VOLSKIN_unknown", ""])
    doc.json.setdefault("extensionsRequired", []).append(ext)
    if rng.random() < 0.5:
        doc.json.setdefault("extensionsUsed", []).append(ext)
    return "extensionsRequired += %r" % ext


def m_truncate_text(doc, rng):
    def edit(data, r):
        return data[:r.randrange(len(data) + 1)]
    if doc.kind != "gltf":
        return None
    doc.post.append(edit)
    return "truncate the JSON text"


def m_text_bytes(doc, rng):
    def edit(data, r):
        data = bytearray(data)
        for _ in range(r.choice([1, 4, 32])):
            k = r.randrange(len(data))
            op = r.random()
            if op < 0.4:
                data[k] ^= 1 << r.randrange(8)
            elif op < 0.7:
                data[k:k] = bytes([r.choice(b'{}[]",:0-.eE\\\x00\xff')])
            else:
                del data[k]
        return bytes(data)
    doc.post.append(edit)
    return "flip/insert/delete bytes in the file"


# GLB-level mutations (applied to the serialised container)


def glb_edit(fn, desc):
    def mutation(doc, rng):
        if doc.kind != "glb":
            return None
        doc.post.append(fn)
        return desc
    return mutation


def g_header(data, r):
    data = bytearray(data)
    what = r.choice(["magic", "version", "length_small", "length_big", "length_zero", "length_max"])
    if what == "magic":
        data[r.randrange(4)] ^= 1 << r.randrange(8)
    elif what == "version":
        struct.pack_into("<I", data, 4, r.choice([0, 1, 3, 2 ** 32 - 1]))
    else:
        v = {"length_small": len(data) - r.randrange(1, 64), "length_big": len(data) + r.randrange(1, 1 << 20),
             "length_zero": 0, "length_max": 2 ** 32 - 1}[what]
        struct.pack_into("<I", data, 8, max(0, v))
    return bytes(data)


def g_chunk_length(data, r):
    data = bytearray(data)
    jlen = struct.unpack_from("<I", data, 12)[0]
    offsets = [12] + ([20 + jlen] if 20 + jlen + 8 <= len(data) else [])
    off = r.choice(offsets)
    cur = struct.unpack_from("<I", data, off)[0]
    v = r.choice([0, 1, cur + 1, cur - 1, cur + 4, max(cur - 4, 0), cur * 2, 2 ** 31, 2 ** 32 - 1, 2 ** 32 - 8])
    struct.pack_into("<I", data, off, max(0, min(v, 2 ** 32 - 1)))
    if r.random() < 0.3:
        struct.pack_into("<I", data, off + 4, r.choice([0, CHUNK_BIN, CHUNK_JSON, 0x12345678]))
    return bytes(data)


def g_flip_region(region):
    def fn(data, r):
        data = bytearray(data)
        jlen = struct.unpack_from("<I", data, 12)[0]
        lo, hi = {"header": (0, 20), "json": (20, 20 + jlen), "bin": (min(28 + jlen, len(data)), len(data))}[region]
        if hi <= lo:
            return bytes(data)
        for _ in range(r.choice([1, 2, 8, 64])):
            data[r.randrange(lo, hi)] ^= 1 << r.randrange(8)
        return bytes(data)
    return fn


def g_truncate(data, r):
    return data[:r.randrange(len(data))]


def g_append(data, r):
    extra = bytes(r.randrange(256) for _ in range(r.choice([1, 3, 8, 1000])))
    if r.random() < 0.5:  # a well-formed extra chunk
        extra = struct.pack("<II", 8, 0x41414141) + b"\0" * 8
        data = bytearray(data + extra)
        struct.pack_into("<I", data, 8, len(data))
        return bytes(data)
    return data + extra


def g_drop_bin(data, r):
    jlen = struct.unpack_from("<I", data, 12)[0]
    data = bytearray(data[:20 + jlen])
    struct.pack_into("<I", data, 8, len(data))
    return bytes(data)


def m_glb_bytelength0(doc, rng):
    if doc.kind != "glb" or not doc.json.get("buffers"):
        return None
    doc.json["buffers"][0]["byteLength"] = 0
    return "GLB buffers[0].byteLength = 0"


MUTATIONS = [
    (m_replace_node, 10), (m_delete_key, 5), (m_duplicate_element, 3), (m_swap_indices, 3),
    (m_accessor_field, 10), (m_bufferview_field, 7), (m_buffer_field, 3), (m_sparse, 4), (m_node_trs, 6),
    (m_skin, 3), (m_instances, 1), (m_anim_times, 5), (m_float_data, 6), (m_index_data, 3), (m_uri, 4),
    (m_data_uri, 4), (m_bin_file, 4), (m_animation_struct, 3), (m_extras_deep, 1), (m_extensions, 1),
    (m_truncate_text, 2), (m_text_bytes, 3),
    (glb_edit(g_header, "GLB header field"), 3), (glb_edit(g_chunk_length, "GLB chunk length/type"), 4),
    (glb_edit(g_flip_region("header"), "GLB header byte flips"), 2),
    (glb_edit(g_flip_region("json"), "GLB JSON chunk byte flips"), 3),
    (glb_edit(g_flip_region("bin"), "GLB BIN chunk byte flips"), 4),
    (glb_edit(g_truncate, "GLB truncated"), 3), (glb_edit(g_append, "GLB garbage appended"), 2),
    (glb_edit(g_drop_bin, "GLB BIN chunk removed"), 1), (m_glb_bytelength0, 2),
]
BINARY_FIRST = {m_anim_times, m_float_data, m_index_data}


def mutate(doc, rng):
    n = rng.choice([1, 1, 1, 1, 2, 2, 3, 5])
    funcs = [f for f, _ in MUTATIONS]
    weights = [w for _, w in MUTATIONS]
    chosen = [rng.choices(funcs, weights)[0] for _ in range(n)]
    # Buffer edits need the seed's own layout, so they go before JSON edits.
    chosen.sort(key=lambda f: 0 if f in BINARY_FIRST else 1)
    doc.post_rng = random.Random(rng.random())
    for f in chosen:
        for _ in range(5):
            try:
                d = f(doc, rng)
            except (TypeError, AttributeError, KeyError, IndexError, ValueError):
                d = None  # an earlier mutation replaced the structure this one edits
            if d:
                doc.notes.append(d)
                break
    if not doc.notes:
        doc.notes.append(m_replace_node(doc, rng))


# ----------------------------------------------------------------------------------------------
# Running volskin


class Run:
    def __init__(self, argv, code, signal_no, timed_out, seconds, rss_kb, stdout, stderr, sent=None):
        self.argv, self.code, self.signal, self.timed_out = argv, code, signal_no, timed_out
        self.seconds, self.rss_kb, self.stdout, self.stderr, self.sent = seconds, rss_kb, stdout, stderr, sent


def handler_installed(pid, sig):
    """Whether process pid catches sig now (/proc/PID/status SigCgt); None when unknown."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("SigCgt:"):
                    return bool((int(line.split()[1], 16) >> (sig - 1)) & 1)
    except (OSError, ValueError):
        pass
    return None


def run_cmd(argv, cwd, opts, log_prefix, send=None, fsize=None):
    """Runs argv with the time and memory limits. send = (signal, delay_s) to deliver once."""
    mem = opts.mem_mb << 20

    def limits():  # runs in the child between fork and exec: only async-safe calls
        resource.setrlimit(resource.RLIMIT_AS, (mem, mem))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))

    if fsize is not None:
        # An ignored SIGXFSZ survives exec: writes beyond the limit then fail with EFBIG instead of killing.
        argv = ["/bin/sh", "-c", 'trap "" XFSZ; exec "$0" "$@"'] + list(argv)

    import subprocess
    # Pipes, not files: RLIMIT_FSIZE would also cut files we let the child write its messages to.
    p = subprocess.Popen(argv, cwd=cwd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=limits, start_new_session=True)
    captured = {}

    def drain(name, stream):
        chunks, size = [], 0
        while True:
            b = stream.read1(65536) if hasattr(stream, "read1") else stream.read(65536)
            if not b:
                break
            if size < (1 << 20):
                chunks.append(b)
            size += len(b)
        captured[name] = b"".join(chunks)[:1 << 20]
        captured[name + "_size"] = size
    readers = [threading.Thread(target=drain, args=("out", p.stdout)), threading.Thread(target=drain, args=("err", p.stderr))]
    for t in readers:
        t.start()
    t0 = time.monotonic()
    sent, timed_out = None, False
    while True:
        pid, status, ru = os.wait4(p.pid, os.WNOHANG)
        if pid:
            break
        now = time.monotonic() - t0
        if send and sent is None and now >= send[1]:
            installed = handler_installed(p.pid, send[0])
            os.kill(p.pid, send[0])
            sent = (send[0], now, installed)
        if now > opts.timeout and not timed_out:
            timed_out = True
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        nap = 0.002 if now < 0.1 else 0.01
        if send and sent is None:
            nap = min(nap, max(0.0001, send[1] - now))
        time.sleep(nap)
    seconds = time.monotonic() - t0
    p.returncode = 0  # reaped above; keeps Popen from waiting again
    try:
        os.killpg(p.pid, signal.SIGKILL)  # anything the command left behind holding the pipes
    except (ProcessLookupError, PermissionError):
        pass
    for t in readers:
        t.join()
    p.stdout.close()
    p.stderr.close()
    code = os.WEXITSTATUS(status) if os.WIFEXITED(status) else None
    sig = os.WTERMSIG(status) if os.WIFSIGNALED(status) else None
    stdout, stderr = captured.get("out", b""), captured.get("err", b"")
    if log_prefix:
        with open(log_prefix + ".stderr", "wb") as f:
            f.write(stderr)
    return Run(argv, code, sig, timed_out, seconds, ru.ru_maxrss, stdout, stderr, sent)


# ----------------------------------------------------------------------------------------------
# Output checks


def check_obj(path):
    with open(path, "rb") as f:
        data = f.read()
    if not data.endswith(b"\n"):
        return "does not end with a newline (truncated?)"
    nv = 0
    for ln, line in enumerate(data.split(b"\n"), 1):
        if line.startswith(b"v "):
            parts = line.split()
            if len(parts) != 4:
                return "line %d: v line with %d numbers" % (ln, len(parts) - 1)
            try:
                xs = [float(x) for x in parts[1:]]
            except ValueError:
                return "line %d: unparseable v line %r" % (ln, line[:80])
            if not all(math.isfinite(x) for x in xs):
                return "line %d: non-finite vertex %r" % (ln, line[:80])
            nv += 1
        elif line.startswith(b"vn "):
            parts = line.split()
            try:
                if len(parts) != 4 or not all(math.isfinite(float(x)) for x in parts[1:]):
                    return "line %d: bad vn line %r" % (ln, line[:80])
            except ValueError:
                return "line %d: unparseable vn line %r" % (ln, line[:80])
    if nv == 0:
        return "no vertices"
    return None


def check_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    try:
        jb, bin_chunk = parse_glb(data)
        j = strict_json(jb.decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as e:
        return "invalid glb: %s" % e
    for ai, acc in enumerate(j.get("accessors", [])):
        if acc.get("componentType") != 5126 or "bufferView" not in acc or bin_chunk is None:
            continue
        try:
            bv = j["bufferViews"][acc["bufferView"]]
            nc = TYPE_COMPONENTS[acc["type"]]
            stride = bv.get("byteStride") or 4 * nc
            start = bv.get("byteOffset", 0) + acc.get("byteOffset", 0)
            end = start + (acc["count"] - 1) * stride + 4 * nc
            if end > bv.get("byteOffset", 0) + bv["byteLength"] or end > len(bin_chunk):
                return "accessors[%d] runs past its buffer view / the BIN chunk" % ai
            if stride == 4 * nc:
                vals = array.array("f")
                vals.frombytes(bin_chunk[start:end])
                if sys.byteorder != "little":
                    vals.byteswap()
                if not all(math.isfinite(v) for v in vals):
                    return "accessors[%d] holds non-finite floats" % ai
        except (KeyError, IndexError, TypeError) as e:
            return "accessors[%d]: %r" % (ai, e)
    return None


def check_csv(path, rows_expected=None):
    with open(path, "rb") as f:
        text = f.read().decode("utf-8", "replace")
    lines = text.split("\n")
    if lines[0] != REPORT_HEADER:
        return "bad header %r" % lines[0][:120]
    if not text.endswith("\n"):
        return "does not end with a newline"
    rows = [l for l in lines[1:] if l]
    if re.search(r"nan|inf", text[len(REPORT_HEADER):], re.IGNORECASE):
        return "contains nan/inf text"
    for k, row in enumerate(rows):
        fields = row.split(",")
        if len(fields) != 13:
            return "row %d has %d fields" % (k, len(fields))
        if fields[12] not in EXACT_METHODS:
            return "row %d: exact_method %r" % (k, fields[12][:40])
        for x in fields[:12]:
            if x:
                try:
                    float(x)
                except ValueError:
                    return "row %d: unparseable %r" % (k, x[:40])
    if rows_expected is not None and len(rows) != rows_expected:
        return "%d rows for %d frame files" % (len(rows), rows_expected)
    return None


FRAME_RE = re.compile(r"^frame_(\d+)\.(obj|glb)$")
# The vat.json keys `diff` reads to rebuild the frames; the others describe the bake for an engine.
VAT_JSON_READ = ("format", "version", "vertex_count", "frame_count", "width", "height", "rows_per_frame",
                 "used_height", "encoding", "precision", "files")
ANY_FRAME_RE = re.compile(r"^frame_(\d+)\.(obj|glb|rigdelta|vatframe)$")  # a farm chunk's too


def list_output(out_dir):
    frames, temps, others = {}, [], []
    if not os.path.isdir(out_dir):
        return frames, temps, others
    for dirpath, _, files in os.walk(out_dir):
        for name in files:
            rel = os.path.relpath(os.path.join(dirpath, name), out_dir)
            m = FRAME_RE.match(name)
            if name.startswith(".") and ".tmp" in name:
                temps.append(rel)
            elif m and dirpath == out_dir:
                frames[int(m.group(1))] = rel
            else:
                others.append(rel)
    return frames, temps, others


def check_frames(out_dir, frames):
    for k in sorted(frames):
        path = os.path.join(out_dir, frames[k])
        err = check_obj(path) if path.endswith(".obj") else check_glb(path)
        if err:
            return "%s: %s" % (frames[k], err)
    return None


def gap_after_prefix(frames):
    ks = sorted(frames)
    return [k for i, k in enumerate(ks) if k != i]


def hash_tree(path):
    h = {}
    for dirpath, dirs, files in os.walk(path):
        for name in files:
            p = os.path.join(dirpath, name)
            try:
                st = os.lstat(p)
                if stat.S_ISREG(st.st_mode) and st.st_size < (256 << 20):
                    with open(p, "rb") as f:
                        h[os.path.relpath(p, path)] = hashlib.sha256(f.read()).hexdigest()
            except OSError:
                pass
    return h


# ----------------------------------------------------------------------------------------------
# Cases


class Failure(Exception):
    pass


class Case:
    def __init__(self, index, opts, seeds):
        self.index, self.opts, self.seeds = index, opts, seeds
        self.rng = random.Random("%s:%d" % (opts.seed, index))
        self.dir = os.path.join(opts.work, "case_%06d" % index)
        self.in_dir = os.path.join(self.dir, "in")
        self.kind = ""
        self.notes = []
        self.runs = []
        self.failures = []   # (class, detail)
        self.input_path = None
        self.input_size = 0

    def fail(self, cls, detail):
        self.failures.append((cls, detail))

    # -- inputs
    def write_doc(self, doc, name=None):
        os.makedirs(self.in_dir, exist_ok=True)
        data = doc.serialise()
        name = name or ("m_" + doc.name)
        path = os.path.join(self.in_dir, name)
        for rel, content in doc.side.items():
            p = os.path.join(self.in_dir, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "wb") as f:
                f.write(content)
        for rel, what in doc.special:
            p = os.path.join(self.in_dir, rel)
            if os.path.lexists(p):
                continue
            if what == "dir":
                os.makedirs(p)
            elif what == "fifo":
                os.mkfifo(p)
            elif what.startswith("symlink:"):
                os.symlink(what[8:], p)
        with open(path, "wb") as f:
            f.write(data)
        self.input_path = path
        self.input_size = len(data) + sum(len(c) for c in doc.side.values())
        return path

    def pick_seed(self, small=False):
        seeds = [s for s in self.seeds if not small or os.path.getsize(s) < 40000] or self.seeds
        return self.rng.choice(seeds)

    def bake_args(self, inp, out, fmt, extra=None, fps=None):
        r = self.rng
        a = [self.opts.volskin, "bake", inp, "-o", out, "--format", fmt]
        extra = list(extra or [])
        if r.random() < 0.25:
            a += ["--oracle", "off"]
        x = r.random()
        if x < 0.2:
            a += ["--correction", "normal"]
        elif x < 0.3:
            a += ["--correction", "none"]
        if "--threads" in extra:
            pass
        elif r.random() < 0.25:
            a += ["--threads", "2"]
        elif r.random() < 0.3:
            a += ["--threads", "1"]
        if r.random() < 0.08:
            a += ["--close-holes"]
        if r.random() < 0.1:
            a += ["--reference", r.choice(["morphed", "bind", "first-frame"])]
        if r.random() < 0.1:
            a += ["--weighting", "uniform"]
        if r.random() < 0.3:
            a += ["-q"]
        # Big characters bake at a low rate so that a case stays short.
        if fps:
            a += ["--fps", fps]
        elif self.input_size > 150000:
            a += ["--fps", r.choice(["2", "5"])]
        elif r.random() < 0.1:
            # 120 fps only on tiny characters: elbow at 120 fps is a legitimate 10 s bake.
            a += ["--fps", r.choice(["1", "120"]) if self.input_size < 20000 else "1"]
        return a + extra

    def run(self, argv, tag, **kw):
        r = run_cmd(argv, self.dir, self.opts, os.path.join(self.dir, tag), **kw)
        self.runs.append((tag, r))
        return r

    # -- the generic checks
    def check_run(self, r, out_dir=None, inputs_named=None, signalled=False, write_failure=False):
        names = inputs_named or [self.input_path]
        msg = r.stderr.decode("utf-8", "replace")
        small = self.input_size < SMALL_INPUT
        if r.timed_out:
            self.fail("timeout", "no exit within %g s (killed)" % self.opts.timeout)
            return
        killed9 = bool(signalled and r.sent and r.signal == signal.SIGKILL)
        if r.signal is not None and not killed9:
            self.fail("signal", "killed by %s%s" % (signal.Signals(r.signal).name,
                                                   " (we sent %s at %.3f s)" % (signal.Signals(r.sent[0]).name, r.sent[1])
                                                   if r.sent else ""))
            return
        if small and r.rss_kb > self.opts.max_rss_mb * 1024:
            self.fail("memory", "peak RSS %d MB for an input of %d bytes" % (r.rss_kb // 1024, self.input_size))
        if small and r.seconds > self.opts.max_seconds and self.kind != "signal":
            self.fail("slow", "%.1f s for an input of %d bytes" % (r.seconds, self.input_size))
        allowed = {0, 2} | ({130} if r.sent else set())
        if r.code not in allowed and not killed9:
            self.fail("exit-%s" % r.code, first_line(msg))
        if r.code == 2:
            if not any(n and (n in msg or os.path.basename(n) in msg) for n in names):
                self.fail("message-no-file", first_line(msg))
            # The refusal itself: notes and warnings printed before the first
            # frame (the bake's verdict, open parts) may come before it.
            refusal = [l for l in msg.splitlines() if l.strip() and not l.startswith(("note: ", "warning: ", "estimate: "))]
            size = sum(len(l) + 1 for l in refusal)
            if size > self.opts.max_message:
                self.fail("message-long", "%d bytes: %s" % (size, first_line(msg)))
            elif len(refusal) > 1:
                self.fail("message-multiline", "%d lines: %s" % (len(refusal), first_line(msg)))
        if out_dir is None:
            return
        frames, temps, others = list_output(out_dir)
        if temps and not killed9:
            self.fail("temp-left", ", ".join(sorted(temps)[:5]))
        bad = check_frames(out_dir, frames)
        if bad:
            self.fail("bad-output", bad)
        if r.code == 0:
            if "--format" in r.argv and r.argv[r.argv.index("--format") + 1] == "rig":
                rigs = [o for o in others if o.endswith(".glb")]
                if not rigs:
                    self.fail("bad-output", "exit 0 but no rig glb")
                for g in rigs:
                    err = check_glb(os.path.join(out_dir, g))
                    if err:
                        self.fail("bad-output", "%s: %s" % (g, err))
            csv = os.path.join(out_dir, "volume.csv")
            if not os.path.isfile(csv):
                self.fail("bad-output", "exit 0 but no volume.csv")
            else:
                fmt = r.argv[r.argv.index("--format") + 1] if "--format" in r.argv else "obj"
                err = check_csv(csv, len(frames) if fmt in ("obj", "glb") else None)
                if err:
                    self.fail("bad-output", "volume.csv: " + err)
        elif r.code in (2, 130) or killed9:
            gaps = gap_after_prefix(frames)
            if gaps and not killed9:  # after kill -9 frames of several threads may be missing in between
                self.fail("partial-gap", "exit %s left frames %s after a gap (%d frames in all)"
                          % (r.code if r.code is not None else "SIGKILL", gaps[:5], len(frames)))
            if r.code == 2 and frames and not write_failure:
                self.fail("partial-output", "exit 2 (%s) but %d frame files left" % (first_line(msg)[:100], len(frames)))
            if r.code == 130 and os.path.exists(os.path.join(out_dir, "volume.csv")):
                self.fail("partial-output", "exit 130 but volume.csv written")

    # -- case kinds
    def mutation_case(self):
        doc = Doc(self.pick_seed())
        mutate(doc, self.rng)
        self.notes = ["seed " + os.path.relpath(doc.seed_path, ROOT)] + doc.notes
        inp = self.write_doc(doc)
        before = hash_tree(self.in_dir)
        fmt = FORMATS[self.index % 4]
        out = os.path.join(self.dir, "out")
        r = self.run(self.bake_args(inp, out, fmt), "bake")
        self.check_run(r, out)
        if self.rng.random() < 0.2:
            args = [self.opts.volskin, "info", inp] + (["--no-exact"] if self.rng.random() < 0.5 else [])
            self.check_run(self.run(args, "info"))
        if hash_tree(self.in_dir) != before:
            self.fail("input-modified", "files in the input folder changed")

    def signal_case(self):
        r = self.rng
        doc = Doc(self.pick_animated(small=r.random() < 0.8))
        if r.random() < 0.3:
            mutate(doc, r)
        inp = self.write_doc(doc)
        sig = r.choice([signal.SIGTERM, signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
        delay = r.choice([0.0, 0.0005, 0.002, 0.01, 0.03, 0.1, r.uniform(0, 1.0), r.uniform(0, 3.0)])
        fmt = FORMATS[self.index % 4]
        out = os.path.join(self.dir, "out")
        # A high rate makes the bake last long enough to be interrupted half-way.
        argv = self.bake_args(inp, out, fmt, fps="60" if self.input_size > 150000 else "240")
        self.notes = ["seed " + os.path.relpath(doc.seed_path, ROOT)] + doc.notes + [
            "send %s after %.4f s" % (signal.Signals(sig).name, delay)]
        run = self.run(argv, "bake", send=(sig, delay))
        if run.sent:
            self.notes.append("sent at %.4f s" % run.sent[1])
        if run.sent and sig != signal.SIGKILL and run.signal == sig:
            if run.sent[2] is False and run.sent[1] < self.opts.handler_grace:
                # Sent while the dynamic loader ran, before any of volskin's code: nothing can catch it.
                self.notes.append("sent before volskin installed its handler (process start-up)")
            else:
                self.fail("signal-not-handled", "%s at %.4f s killed the process instead of exit 130%s"
                          % (signal.Signals(sig).name, run.sent[1],
                             " (no handler installed yet)" if run.sent[2] is False else ""))
            run.signal = None  # already classified
            run.code = 130
        self.check_run(run, out, signalled=True)

    def concurrent_case(self):
        r = self.rng
        doc = Doc(self.pick_seed(small=r.random() < 0.7))
        inp = self.write_doc(doc)
        out = os.path.join(self.dir, "out")
        if r.random() < 0.5:
            os.makedirs(out)
        fmt = r.choice(["obj", "glb"])
        force = r.random() < 0.4
        skew = r.choice([0.0, 0.0, 0.002, 0.01, 0.05])
        # Different frame counts: mixed output shows in the report's row count.
        fps = ["240", "60"] if self.input_size < 150000 else ["30", "10"]
        argvs = [[self.opts.volskin, "bake", inp, "-o", out, "--format", fmt, "--fps", f, "-q"]
                 + (["--force"] if force else []) for f in fps]
        self.notes = ["seed " + os.path.relpath(doc.seed_path, ROOT),
                      "two bakes into one folder at once (fps %s, second %.3f s later%s)"
                      % ("/".join(fps), skew, ", both --force" if force else "")]
        results = [None, None]

        def go(k):
            if k:
                time.sleep(skew)
            results[k] = run_cmd(argvs[k], self.dir, self.opts, os.path.join(self.dir, "bake%d" % k))
        ts = [threading.Thread(target=go, args=(k,)) for k in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        for k, rr in enumerate(results):
            self.runs.append(("bake%d" % k, rr))
        codes = [rr.code for rr in results]
        for rr in results:
            if rr.timed_out or rr.signal is not None or rr.code not in (0, 2):
                self.check_run(rr)
        frames, temps, _ = list_output(out)
        if temps:
            self.fail("temp-left", ", ".join(temps[:5]))
        bad = check_frames(out, frames)
        if bad:
            self.fail("bad-output", "after two concurrent bakes: " + bad)
        csv = os.path.join(out, "volume.csv")
        if os.path.isfile(csv) and fmt in ("obj", "glb"):
            err = check_csv(csv, len(frames))
            if err:
                self.fail("concurrent-mixed-output", "exit codes %s; volume.csv: %s" % (codes, err))
        # With --force both may succeed one after the other (the second replaces the first's frames, which the
        # report check above sees if they mix); without it the second must find the folder locked or not empty.
        if codes == [0, 0] and not force:
            self.fail("concurrent-no-lock", "both bakes exited 0 writing into the same folder")
        self.notes.append("exit codes %s" % codes)

    def write_failure_case(self):
        """A stand-in for a full disk: RLIMIT_FSIZE makes writes beyond a size fail with EFBIG. The limit
        is drawn between the sizes of the files a normal bake writes, so some frames fit and some do not."""
        r = self.rng
        doc = Doc(self.pick_animated(small=True))
        inp = self.write_doc(doc)
        fmt = r.choice(["obj", "obj", "glb", "rig"])
        threads = r.choice(["1", "2", "2"])
        ref = os.path.join(self.dir, "ref")
        base = [self.opts.volskin, "bake", inp, "--format", fmt, "--threads", threads, "-q"]
        rr = self.run(base[:3] + ["-o", ref] + base[3:], "reference")
        sizes = sorted(os.path.getsize(os.path.join(dp, f)) for dp, _, fs in os.walk(ref) for f in fs)
        frame_sizes = sorted(os.path.getsize(os.path.join(ref, f)) for f in os.listdir(ref) if FRAME_RE.match(f)) \
            if os.path.isdir(ref) else []
        if rr.code != 0 or not sizes:
            self.notes = ["seed " + os.path.relpath(doc.seed_path, ROOT), "reference bake failed: exit %s" % rr.code]
            self.check_run(rr)
            return
        shutil.rmtree(ref, ignore_errors=True)
        # One byte less than some frame: that frame and the larger ones fail, the smaller ones are written.
        limit = r.choice([0, r.randrange(sizes[0], sizes[-1] + 1)] +
                         ([r.choice(frame_sizes) - 1] * 4 if frame_sizes else [sizes[0]]))
        out = os.path.join(self.dir, "out")
        self.notes = ["seed " + os.path.relpath(doc.seed_path, ROOT),
                      "RLIMIT_FSIZE %d bytes (files %d..%d bytes; writes beyond the limit fail with EFBIG, as on a "
                      "full disk), --threads %s" % (limit, sizes[0], sizes[-1], threads)]
        r2 = self.run(base[:3] + ["-o", out] + base[3:], "bake", fsize=limit)
        self.check_run(r2, out, inputs_named=[self.input_path, out], write_failure=True)
        if r2.code == 0 and limit < sizes[-1]:
            self.fail("write-failure-exit-0", "exit 0 although files up to %d bytes could not be written (limit %d)"
                      % (sizes[-1], limit))

    def resource_case(self):
        r = self.rng
        what = r.choice(["dev_zero", "fifo", "directory", "big_file", "huge_count", "huge_count", "sparse_max",
                         "instances", "frames_1e6", "empty", "dev_zero_bin"])
        os.makedirs(self.in_dir, exist_ok=True)
        self.notes = ["resource: " + what]
        if what in ("dev_zero", "fifo", "directory", "big_file", "empty"):
            ext = r.choice([".glb", ".gltf"])
            inp = os.path.join(self.in_dir, "x" + ext)
            if what == "dev_zero":
                os.symlink("/dev/zero", inp)
            elif what == "fifo":
                os.mkfifo(inp)
            elif what == "directory":
                os.makedirs(inp)
            elif what == "empty":
                open(inp, "wb").close()
            else:
                with open(inp, "wb") as f:
                    f.write(GLB_MAGIC + struct.pack("<II", 2, 0xFFFFFFF0))
                    f.truncate(self.opts.big_file_mb << 20)  # sparse: no disk blocks
            self.input_path, self.input_size = inp, 0 if what != "big_file" else self.opts.big_file_mb << 20
        else:
            doc = Doc(self.pick_seed(small=True) if what != "frames_1e6" else self.pick_animated())
            if what == "huge_count":
                accs = [i for i, a in enumerate(doc.json.get("accessors", []))]
                i = r.choice(accs)
                acc = doc.json["accessors"][i]
                acc.pop("bufferView", None)
                acc.pop("byteOffset", None)
                acc.pop("sparse", None)
                acc["count"] = 2 ** 25
                if r.random() < 0.5:  # the whole vertex stream
                    for ai in set(sum((list(p.get("attributes", {}).values()) for m in doc.json.get("meshes", [])
                                       for p in m.get("primitives", [])), [])):
                        a = doc.json["accessors"][ai]
                        a.pop("bufferView", None)
                        a.pop("byteOffset", None)
                        a["count"] = 2 ** 25
                    self.notes.append("every vertex attribute: count 2^25, no bufferView")
                self.notes.append("accessors[%d].count = 2^25 without bufferView" % i)
            elif what == "sparse_max":
                # Near the loader's limit of elements, all zeros but one sparse value: 4 bytes of data.
                accs = [i for i, a in enumerate(doc.json.get("accessors", [])) if a.get("type") == "VEC3"]
                i = r.choice(accs)
                acc = doc.json["accessors"][i]
                acc.pop("bufferView", None)
                acc.pop("byteOffset", None)
                n = r.choice([2 ** 24, 44739242, 44739243])  # 44739242: the loader's limit for a VEC3
                bvs = doc.json.setdefault("bufferViews", [])
                bvs.append({"buffer": 0, "byteOffset": 0, "byteLength": 4})
                bvs.append({"buffer": 0, "byteOffset": 0, "byteLength": 12})
                acc["count"] = n
                acc["sparse"] = {"count": 1, "indices": {"bufferView": len(bvs) - 2, "componentType": 5121},
                                 "values": {"bufferView": len(bvs) - 1}}
                self.notes.append("accessors[%d]: count %d, no bufferView, sparse count 1" % (i, n))
            elif what == "instances":
                d = None
                for _ in range(3):
                    d = m_instances(doc, random.Random(4095))
                    if d:
                        break
                self.notes.append(d or "no skinned node to instance")
            elif what == "frames_1e6":
                times = accessor_uses(doc).get("time", [])
                for ai in times:
                    vals = read_floats(doc, ai)
                    if vals:
                        n = len(vals)
                        t = [33333.0 * k / max(n - 1, 1) for k in range(n)]
                        write_floats(doc, ai, [[x] for x in t])
                        doc.json["accessors"][ai]["min"], doc.json["accessors"][ai]["max"] = [0.0], [33333.0]
                self.notes.append("every clip spans 0..33333 s (999,991 frames at 30 fps)")
            else:  # dev_zero_bin
                m_uri(doc, _FixedChoice("zero_link"))
            self.notes.insert(1, "seed " + os.path.relpath(doc.seed_path, ROOT))
            inp = self.write_doc(doc)
        out = os.path.join(self.dir, "out")
        fmt = r.choice(["none", "obj", "glb"])
        rr = self.run([self.opts.volskin, "bake", inp, "-o", out, "--format", fmt, "-q"], "bake")
        self.check_run(rr, out)
        if r.random() < 0.5:
            self.check_run(self.run([self.opts.volskin, "info", inp], "info"))

    def pick_animated(self, small=True):
        for _ in range(20):
            s = self.pick_seed(small=small)
            d = Doc(s)
            if d.json.get("animations") and any(read_floats(d, ai) for ai in accessor_uses(d).get("time", [])):
                return s
        return self.pick_seed()

    # -- the farm's files: manifests, chunk files, VAT folders
    def farm_case(self):
        """A plan of a small seed, then one of: its manifest tampered with (folders that escape, header
        options plan refuses, frames past the clip, a changed input, random bytes) before its tasks and
        merge; a chunk file damaged between the tasks and the merge; a merged VAT folder tampered with
        before `diff`. Every run exits 0 or 2 (75 never: these are permanent errors), names a file of the
        farm on exit 2, writes nothing outside the farm, leaves no temporary file, and a merge that refuses
        moves no frame into the bake folder."""
        r = self.rng
        doc = Doc(self.pick_animated(small=True))
        inp = self.write_doc(doc)
        before = hash_tree(self.in_dir)
        escape = os.path.join(self.dir, "escape")
        os.makedirs(escape)
        with open(os.path.join(escape, "frame_0000.obj"), "w") as f:
            f.write("the victim's\n")
        farm = os.path.join(self.dir, "farm")
        fmt = r.choice(["obj", "glb", "rig", "vat", "none"])
        target = r.choice(["manifest", "manifest", "chunk", "chunk"] + (["vat_folder"] if fmt == "vat" else []))
        argv = [self.opts.volskin, "plan", inp, "-o", farm, "--chunk", str(r.choice([1, 2, 3, 5, 10])),
                "--format", fmt, "--fps", r.choice(["2", "5", "10"]), "--oracle", "off", "-q"]
        self.notes = ["seed " + os.path.relpath(doc.seed_path, ROOT), "farm case: %s, format %s" % (target, fmt)]
        rp = self.run(argv, "plan")
        self.check_run(rp)
        if rp.code != 0:
            return
        manifest = os.path.join(farm, "plan.jsonl")
        lines = open(manifest, "rb").read().split(b"\n")[:-1]
        if target == "manifest":
            self.notes.append(self.tamper_manifest(manifest, lines, inp))
        tasks = len(lines) - 1
        for i in range(min(tasks, 12)):
            rt = self.run([self.opts.volskin, "bake", "-q", "--task", str(i), manifest], "task")
            self.farm_check(rt, [manifest, farm, inp], farm)
        if tasks > 12:
            return
        if target == "chunk":
            what = self.damage_chunk(farm)
            if what is None:
                return
            self.notes.append(what)
        rm = self.run([self.opts.volskin, "merge", farm], "merge")
        self.farm_check(rm, [manifest, farm, inp], farm)
        if rm.code == 2 and target == "chunk":
            for dirpath, dirs, files in os.walk(farm):
                if "chunks" in dirs and any(ANY_FRAME_RE.match(n) for n in files):
                    self.fail("farm-moved-on-refusal", "merge exit 2 but frames moved into %s"
                              % os.path.relpath(dirpath, self.dir))
        if target == "vat_folder" and rm.code == 0:
            self.tamper_vat_folder(farm)
        if hash_tree(escape) != {"frame_0000.obj": hashlib.sha256(b"the victim's\n").hexdigest()}:
            self.fail("farm-escape", "a file outside the farm was written: %s" % sorted(hash_tree(escape)))
        if hash_tree(self.in_dir) != before:
            self.fail("input-modified", "files in the input folder changed")

    def farm_check(self, r, names, farm):
        if r.code == 75:
            msg = r.stderr.decode("utf-8", "replace")
            self.fail("farm-exit-75", "a permanent error called worth retrying: " + first_line(msg))
            return
        self.check_run(r, inputs_named=names)
        _, temps, _ = list_output(farm)
        temps = [t for t in temps if "/chunks/" not in "/" + t]
        if temps:
            self.fail("temp-left", ", ".join(sorted(temps)[:5]))

    def tamper_manifest(self, manifest, lines, inp):
        r = self.rng
        header, tasks = json.loads(lines[0]), [json.loads(l) for l in lines[1:]]
        k = r.randrange(len(tasks))
        what = r.choice(["folder", "folder", "bake_args", "last", "format", "input", "field", "bytes"])
        if what == "folder":
            tasks[k]["folder"] = r.choice(["../escape", os.path.join(self.dir, "escape"), "x/../../escape",
                                           "a\u0000b", "x" * 5000, "", ".", "..", "/"])
        elif what == "bake_args":
            header["bake_args"].append(r.choice([
                "--report-components=" + os.path.join(self.dir, "escape", "c.csv"),
                "--report=" + os.path.join(self.dir, "escape", "r.csv"), "--output=" + os.path.join(self.dir, "escape"),
                "--force=true", "--frames=0-1", "--format=zip", "--format=obj", "--fps=-1", "--max-frames=0",
                "--normal-smoothing=1000000000", "--start=nan", "stray.gltf", "--check=" + self.dir]))
        elif what == "last":
            tasks[k]["last"] = r.choice([2000000000, 40000, 999, tasks[k]["first"] + 100, 2 ** 64 - 1, -1])
        elif what == "format":
            header["format"] = r.choice(["zip", "", "OBJ", "vat" if header["format"] != "vat" else "obj"])
        elif what == "input":
            tasks[k][r.choice(["input_hash", "input_bytes"])] = r.choice(["fnv1a64:0000000000000000", 1, "x"])
        elif what == "field":
            del tasks[k][r.choice(list(tasks[k].keys()))]
        text = "\n".join([json.dumps(header)] + [json.dumps(t) for t in tasks]) + "\n"
        data = bytearray(text.encode())
        if what == "bytes":
            for _ in range(r.choice([1, 4, 16])):
                data[r.randrange(len(data))] = r.randrange(256)
        open(manifest, "wb").write(bytes(data))
        return "manifest: %s (task %d)" % (what, k)

    def damage_chunk(self, farm):
        r = self.rng
        files = []
        for dirpath, _, names in os.walk(farm):
            if "/chunks/" in dirpath + "/":
                files += [os.path.join(dirpath, n) for n in names
                          if ANY_FRAME_RE.match(n) or n in ("volume.csv", "vat_errors.bin")]
        if not files:
            return None
        path = r.choice(sorted(files))
        data = open(path, "rb").read()
        what = r.choice(["truncate", "empty", "random", "nan", "inf", "big", "append", "delete", "symlink", "rename"])
        if what == "truncate":
            data = data[:r.randrange(max(1, len(data)))]
        elif what == "empty":
            data = b""
        elif what == "random":
            data = bytes(r.randrange(256) for _ in range(max(1, len(data))))
        elif what in ("nan", "inf", "big") and len(data) >= 8 and path.endswith((".rigdelta", ".vatframe", ".bin")):
            v = {"nan": math.nan, "inf": math.inf, "big": 1e39}[what]
            at = 8 * r.randrange(len(data) // 8)
            data = data[:at] + struct.pack("<d", v) + data[at + 8:]
        elif what in ("nan", "inf", "big") and path.endswith(".obj"):
            data = re.sub(rb"\nv [^ ]+", b"\nv " + {"nan": b"nan", "inf": b"inf", "big": b"1e400"}[what], data, count=1)
        elif what == "append":
            data += b"\0" * 24
        if what == "delete":
            os.remove(path)
        elif what == "symlink":
            os.remove(path)
            os.symlink(os.path.join(self.dir, "escape", "frame_0000.obj"), path)
        elif what == "rename":
            os.rename(path, path + ".glb" if not path.endswith(".glb") else path[:-4] + ".obj")
        else:
            open(path, "wb").write(data)
        return "chunk: %s %s" % (what, os.path.relpath(path, self.dir))

    def tamper_vat_folder(self, farm):
        r = self.rng
        folders = [d for d, _, names in os.walk(farm) if "vat.json" in names]
        if not folders:
            return
        folder = r.choice(sorted(folders))
        copy = folder + "_original"
        shutil.copytree(folder, copy)
        name = r.choice(["vat.json", "positions.exr", "normals.exr", "mesh.glb", "volume.csv"])
        path = os.path.join(folder, name)
        if not os.path.exists(path):
            return
        data = bytearray(open(path, "rb").read())
        what = r.choice(["truncate", "flip", "delete", "json"] if name == "vat.json" else ["truncate", "flip", "delete"])
        if what == "truncate":
            data = data[:r.randrange(max(1, len(data)))]
        elif what == "flip":
            for _ in range(r.choice([1, 8, 64])):
                data[r.randrange(len(data))] = r.randrange(256)
        elif what == "json":
            j = json.loads(bytes(data))
            key = r.choice(sorted(j.keys()))
            j[key] = r.choice([None, -1, 1e39, "x", [], {}])
            what = "json %s=%s" % (key, json.dumps(j[key]))
            data = bytearray(json.dumps(j).encode())
        if what == "delete":
            os.remove(path)
        else:
            open(path, "wb").write(bytes(data))
        self.notes.append("vat folder: %s %s" % (what, name))
        if what.startswith("json ") and what.split()[1].split("=")[0] not in VAT_JSON_READ:
            what = "json-unread"  # a key diff does not need (a description for engines): exit 0 is right
        rd = self.run([self.opts.volskin, "diff", folder, copy, "--tolerance-position", "0", "--tolerance-volume", "0"],
                      "diff")
        msg = rd.stderr.decode("utf-8", "replace") + rd.stdout.decode("utf-8", "replace")
        if rd.timed_out or rd.signal is not None:
            self.check_run(rd)
        elif rd.code not in (0, 1, 2):
            self.fail("diff-exit-%s" % rd.code, first_line(msg))
        elif rd.code == 2 and not (folder in msg or copy in msg or name in msg):
            self.fail("diff-message-no-file", first_line(msg))
        elif rd.code == 0 and name not in ("volume.csv",) and what not in ("flip", "json-unread"):
            self.fail("diff-says-0", "%s %s of a VAT folder: diff exit 0" % (what, name))

    # -- volskin diff
    def diff_case(self):
        base = self.opts.diff_base
        r = self.rng
        fmt = r.choice(["obj", "obj", "glb"])
        src = base[fmt]
        a, b = os.path.join(self.dir, "A"), os.path.join(self.dir, "B")
        shutil.copytree(src, a)
        shutil.copytree(src, b)
        target_dir = r.choice([a, b])
        frames = sorted(f for f in os.listdir(target_dir) if FRAME_RE.match(f))
        what = r.choice(["same", "coord", "nan", "inf", "garbage_num", "short_v", "drop_v", "truncate", "drop_frame",
                         "csv_header", "csv_nan", "csv_drop_row", "csv_garbage", "csv_empty", "csv_missing",
                         "frame_dir", "frame_fifo", "frame_zero", "binary", "face_range", "files_direct",
                         "csv_direct", "missing_side", "csv_value"])
        if fmt == "glb" and what in ("coord", "nan", "inf", "garbage_num", "short_v", "drop_v", "face_range"):
            what = r.choice(["glb_nan", "glb_coord", "binary", "truncate"])
        expect = {"same": {0}, "coord": {1}, "nan": {2}, "inf": {2}, "garbage_num": {2}, "short_v": {2},
                  "drop_v": {1, 2}, "truncate": {1, 2}, "drop_frame": {1}, "csv_header": {2}, "csv_nan": {2},
                  "csv_drop_row": {1, 2}, "csv_garbage": {2}, "csv_empty": {2}, "csv_missing": {0, 1},
                  "frame_dir": {1, 2}, "frame_fifo": {1, 2}, "frame_zero": {2}, "binary": {2}, "face_range": {2},
                  "files_direct": {0, 1}, "csv_direct": {0, 1}, "missing_side": {2}, "glb_nan": {2},
                  "glb_coord": {1}, "csv_value": {1}}[what]
        fpath = os.path.join(target_dir, r.choice(frames))
        csv = os.path.join(target_dir, "volume.csv")
        named = [fpath]

        def edit_v(fn):
            lines = open(fpath).read().split("\n")
            vs = [i for i, l in enumerate(lines) if l.startswith("v ")]
            i = r.choice(vs)
            lines[i] = fn(lines[i])
            if lines[i] is None:
                del lines[i]
            open(fpath, "w").write("\n".join(l for l in lines if l is not None))

        def set_coord(v):
            return lambda l: "v %s %s %s" % tuple([v] + l.split()[2:])
        if what == "coord":
            edit_v(lambda l: "v %r %s %s" % (float(l.split()[1]) + 1.0, l.split()[2], l.split()[3]))
        elif what == "nan":
            edit_v(set_coord(r.choice(["nan", "NaN", "-nan", "nan(0x1)"])))
        elif what == "inf":
            edit_v(set_coord(r.choice(["inf", "-inf", "Infinity", "1e309"])))
        elif what == "garbage_num":
            edit_v(set_coord(r.choice(["1.2.3", "0x10", "abc", "1e", "--1", ""])))
        elif what == "short_v":
            edit_v(lambda l: " ".join(l.split()[:3]))
        elif what == "drop_v":
            edit_v(lambda l: None)
        elif what == "truncate":
            data = open(fpath, "rb").read()
            open(fpath, "wb").write(data[:r.randrange(len(data))])
        elif what == "drop_frame":
            os.remove(os.path.join(target_dir, frames[-1]))
            named = [a, b]
        elif what == "face_range":
            with open(fpath, "a") as f:
                f.write("f 1 2 %d\n" % r.choice([99999, 0, -99999]))
        elif what == "binary":
            data = bytearray(open(fpath, "rb").read())
            for _ in range(64):
                data[r.randrange(len(data))] = r.randrange(256)
            open(fpath, "wb").write(bytes(data))
            if fmt == "obj":
                expect = {1, 2}  # random bytes may still read as numbers
        elif what in ("csv_header", "csv_nan", "csv_drop_row", "csv_garbage", "csv_empty", "csv_missing", "csv_value"):
            named = [csv]
            lines = open(csv).read().split("\n")
            if what == "csv_header":
                lines[0] = lines[0].replace("corrected_volume", "volume_corrected")
            elif what == "csv_nan":
                k = r.randrange(1, len([l for l in lines if l]))
                f = lines[k].split(",")
                f[r.choice([5, 7, 8])] = r.choice(["nan", "NaN", "inf", "-inf"])
                lines[k] = ",".join(f)
            elif what == "csv_value":
                k = r.randrange(1, len([l for l in lines if l]))
                f = lines[k].split(",")
                col = 8 if f[8] else 5  # diff compares the exact volume when the report has one
                f[col] = repr(float(f[col]) * 1.5 + 1.0)
                lines[k] = ",".join(f)
            elif what == "csv_drop_row":
                del lines[r.randrange(1, len([l for l in lines if l]))]
            elif what == "csv_garbage":
                lines[r.randrange(1, len([l for l in lines if l]))] = r.choice(["1,2,3", "a,b,c,d,e,f,g,h,i,j,k,l",
                                                                             "\x00\x01", ",,,,,,,,,,,,,,,,,"])
            elif what == "csv_empty":
                lines = []
            if what == "csv_missing":
                os.remove(csv)
            else:
                open(csv, "w").write("\n".join(lines))
        elif what in ("frame_dir", "frame_fifo", "frame_zero"):
            os.remove(fpath)
            if what == "frame_dir":
                os.makedirs(fpath)
            elif what == "frame_fifo":
                os.mkfifo(fpath)
            else:
                os.symlink("/dev/zero", fpath)
        elif what == "glb_nan" or what == "glb_coord":
            data = bytearray(open(fpath, "rb").read())
            jb, _ = parse_glb(bytes(data))
            j = json.loads(jb)
            acc = next(a for a in j["accessors"] if a.get("type") == "VEC3" and a.get("componentType") == 5126)
            bv = j["bufferViews"][acc["bufferView"]]
            off = 28 + len(jb) + bv.get("byteOffset", 0) + acc.get("byteOffset", 0)
            v = struct.unpack_from("<f", data, off)[0]
            struct.pack_into("<f", data, off, math.nan if what == "glb_nan" else v + 1.0)
            open(fpath, "wb").write(bytes(data))
        elif what == "missing_side":
            shutil.rmtree(target_dir)
            named = [target_dir]
        args = [self.opts.volskin, "diff", a, b]
        if what == "files_direct":
            args = [self.opts.volskin, "diff", os.path.join(a, frames[0]), os.path.join(b, frames[-1])]
            expect = {0} if frames[0] == frames[-1] else {0, 1}
        elif what == "csv_direct":
            args = [self.opts.volskin, "diff", os.path.join(a, "volume.csv"), os.path.join(b, "volume.csv")]
        self.notes = ["diff case: %s on %s (%s frames)" % (what, os.path.relpath(fpath, self.dir), fmt),
                      "expected exit %s" % sorted(expect)]
        if r.random() < 0.3:
            args += ["--csv", os.path.join(self.dir, "diff.csv")]
        rr = self.run(args, "diff")
        if rr.timed_out or rr.signal is not None:
            self.check_run(rr)
            return
        msg = rr.stderr.decode("utf-8", "replace") + rr.stdout.decode("utf-8", "replace")
        if rr.code not in (0, 1, 2):
            self.fail("diff-exit-%s" % rr.code, first_line(msg))
        elif rr.code not in expect:
            cls = "diff-says-0" if rr.code == 0 else "diff-exit-%d-not-%s" % (rr.code, "-".join(map(str, sorted(expect))))
            self.fail(cls, "%s: exit %d, expected %s: %s" % (what, rr.code, sorted(expect), first_line(msg)))
        if rr.code == 2 and not any(os.path.basename(n) in msg or n in msg for n in named + [a, b]):
            self.fail("diff-message-no-file", "%s: %s" % (what, first_line(msg)))
        if rr.code == 2 and len(rr.stderr) > self.opts.max_message:
            self.fail("diff-message-long", "%d bytes" % len(rr.stderr))

    def execute(self):
        shutil.rmtree(self.dir, ignore_errors=True)
        os.makedirs(self.dir)
        # The same draw whatever the options, so that --case I replays case I of a full run.
        kinds = [("mutation", 70), ("signal", 8), ("concurrent", 2), ("write_failure", 4), ("resource", 3),
                 ("diff", 11), ("farm", 8)]
        if self.opts.only:
            kinds = [(k, w) for k, w in kinds if k == self.opts.only]
        self.kind = self.rng.choices([k for k, _ in kinds], [w for _, w in kinds])[0]
        if self.kind == "diff" and not self.opts.diff_base:
            self.kind = "mutation"
        try:
            getattr(self, self.kind + "_case")()
        except Exception as e:  # a bug of the fuzzer itself: report, do not hide
            import traceback
            self.fail("fuzzer-error", "%s: %s" % (type(e).__name__, e))
            with open(os.path.join(self.dir, "fuzzer_error.txt"), "w") as f:
                f.write(traceback.format_exc())
        return self


class _FixedChoice(random.Random):
    """A Random whose choice() of a uri mutation returns a fixed one (the resource generators use it)."""
    def __init__(self, value):
        super().__init__(0)
        self.value = value

    def choice(self, seq):
        return self.value if self.value in seq else seq[0]


def what_was_done(case):
    """The case's recipe without the seed and numbers, to tell apart failures with the same message."""
    steps = [n for n in case.notes if not n.startswith("seed ")]
    blurred = [re.sub(r"\[\d+\]|\d+(\.\d+)?(e[-+]?\d+)?", "", n) for n in steps[:2]]
    return "; ".join(blurred)[:80]


def first_line(msg):
    for line in msg.splitlines():
        line = line.strip()
        if line and not line.startswith(("warning:", "note:")):
            return line[:300]
    return "(no message)"


def signature(cls, detail):
    """Groups failures: the class plus the message with numbers, paths and quoted names blurred."""
    d = re.sub(r"/[^\s:'\"]+", "PATH", detail)
    d = re.sub(r"'[^']*'", "'X'", d)
    d = re.sub(r"\d+(\.\d+)?(e[-+]?\d+)?", "N", d)
    return cls + ": " + d[:110]


# ----------------------------------------------------------------------------------------------
# Driver


def find_seeds():
    pats = [("testdata", (".gltf", ".glb")), ("testdata/features", (".gltf",))]
    seeds = []
    for d, exts in pats:
        p = os.path.join(ROOT, d)
        if os.path.isdir(p):
            seeds += [os.path.join(p, f) for f in sorted(os.listdir(p)) if f.endswith(exts)]
    assets = os.path.normpath(os.path.join(ROOT, "..", "shared", "assets"))
    if os.path.isdir(assets):
        for model in sorted(os.listdir(assets)):
            md = os.path.join(assets, model)
            if not os.path.isdir(md):
                continue
            for sub in sorted(os.listdir(md)):
                sd = os.path.join(md, sub)
                if sub.startswith("glTF") and os.path.isdir(sd):
                    seeds += [os.path.join(sd, f) for f in sorted(os.listdir(sd)) if f.endswith((".gltf", ".glb"))]
    ok = []
    for s in seeds:
        try:
            Doc(s)
            ok.append(s)
        except (ValueError, OSError) as e:
            print("skipping seed %s: %s" % (s, e), file=sys.stderr)
    return ok


def make_diff_base(opts):
    """Two small reference bakes of elbow.gltf (OBJ and glb) for the diff cases."""
    elbow = os.path.join(ROOT, "testdata", "elbow.gltf")
    if not os.path.isfile(elbow):
        return None
    base = {}
    for fmt in ("obj", "glb"):
        d = os.path.join(opts.work, "diff_base_" + fmt)
        shutil.rmtree(d, ignore_errors=True)
        import subprocess
        r = subprocess.run([opts.volskin, "bake", elbow, "-o", d, "--format", fmt, "--fps", "4", "-q"],
                           capture_output=True, timeout=120)
        if r.returncode != 0:
            print("diff cases disabled: the reference bake failed: %s" % r.stderr.decode()[:300], file=sys.stderr)
            return None
        base[fmt] = d
    return base


def save_failure(case, opts, counts):
    for cls, detail in case.failures:
        slug = re.sub(r"[^A-Za-z0-9_.-]+", "_", cls)
        counts[slug] = counts.get(slug, 0) + 1
        if counts[slug] > opts.keep_per_class:
            continue
        dest = os.path.join(opts.out, "failures", slug, "case_%06d" % case.index)
        if os.path.exists(dest):
            continue
        os.makedirs(dest)
        if os.path.isdir(case.in_dir):
            for dirpath, dirs, files in os.walk(case.in_dir):
                rel = os.path.relpath(dirpath, case.in_dir)
                os.makedirs(os.path.join(dest, "in", rel), exist_ok=True)
                for name in files + [d for d in dirs if os.path.islink(os.path.join(dirpath, d))]:
                    p = os.path.join(dirpath, name)
                    st = os.lstat(p)
                    q = os.path.join(dest, "in", rel, name)
                    if stat.S_ISLNK(st.st_mode):
                        os.symlink(os.readlink(p), q)
                    elif stat.S_ISREG(st.st_mode) and st.st_size < (32 << 20):
                        shutil.copy2(p, q)
                    elif stat.S_ISFIFO(st.st_mode):
                        with open(q + ".IS_A_FIFO", "w") as f:
                            f.write("mkfifo %s\n" % name)
                for d in dirs:
                    if not os.path.islink(os.path.join(dirpath, d)):
                        os.makedirs(os.path.join(dest, "in", rel, d), exist_ok=True)
        with open(os.path.join(dest, "reason.txt"), "w") as f:
            f.write("class: %s\n%s\n\ncase %d (%s), seed %r\n" % (cls, detail, case.index, case.kind, opts.seed))
            f.write("replay: scripts/dev/fuzz_mutate.py --seed %s --case %d%s --keep\n\n"
                    % (opts.seed, case.index, " --only " + opts.only if opts.only else ""))
            for n in case.notes:
                f.write("  - %s\n" % n)
            for tag, r in case.runs:
                f.write("\n$ %s\n" % " ".join(r.argv).replace(case.dir + "/", ""))
                f.write("exit %s, signal %s, timed out %s, %.2f s, peak RSS %d MB\n"
                        % (r.code, r.signal, r.timed_out, r.seconds, r.rss_kb // 1024))
                f.write("stderr (%d bytes): %s\n" % (len(r.stderr), r.stderr[:2000].decode("utf-8", "replace")))


def replay(opts):
    """Runs the reproducers of a cases.json (tests/fuzz_cases/) with the same checks; 1 when any fails."""
    with open(os.path.join(opts.replay, "cases.json")) as f:
        cases = json.load(f)
    if opts.match:
        cases = [c for c in cases if re.search(opts.match, c["name"])]
    failed = 0
    for c in cases:
        case = Case(0, opts, [])
        case.dir = os.path.join(opts.work, "replay_" + c["name"])
        case.in_dir = os.path.join(case.dir, "in")
        shutil.rmtree(case.dir, ignore_errors=True)
        os.makedirs(case.in_dir)
        inp = os.path.join(case.in_dir, c["input"])
        setup = c.get("setup", "")
        src = os.path.join(opts.replay, c["input"])
        if os.path.isdir(src):
            shutil.copytree(src, inp)
        elif os.path.isfile(src):
            shutil.copy(src, inp)
        if setup == "dir":
            os.makedirs(inp)
        elif setup == "fifo":
            os.mkfifo(inp)
        elif setup.startswith("fifo:"):
            os.mkfifo(os.path.join(case.in_dir, setup[5:]))
        elif setup.startswith("symlink:"):
            parts = setup.split(":")
            os.symlink(parts[1], os.path.join(case.in_dir, parts[2]) if len(parts) > 2 else inp)
        case.input_path = inp
        case.input_size = os.path.getsize(src) if os.path.isfile(src) else 0
        out = os.path.join(case.dir, "out")
        argv = [opts.volskin] + [a.replace("{input}", inp).replace("{out}", out) for a in c["args"]]
        r = case.run(argv, "run")
        if "expect" in c:
            if r.timed_out or r.signal is not None:
                case.check_run(r)
            elif r.code not in c["expect"]:
                case.fail("exit-%s" % r.code, "expected %s: %s" % (c["expect"], first_line(
                    (r.stderr + r.stdout).decode("utf-8", "replace"))))
        else:
            case.check_run(r, out if c["args"][0] == "bake" else None)
        status = "FAIL" if case.failures else "ok"
        failed += bool(case.failures)
        result = ("signal %s" % signal.Signals(r.signal).name if r.signal else "timeout" if r.timed_out
                  else "exit %s" % r.code)
        print("%-28s %-4s %s, %.1f s, %d MB  %s" % (c["name"], status, result, r.seconds, r.rss_kb // 1024,
                                                 "; ".join("%s: %s" % f for f in case.failures)[:300]))
        if not opts.keep:
            shutil.rmtree(case.dir, ignore_errors=True)
    print("%d of %d reproducers fail" % (failed, len(cases)))
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", type=int, default=300, help="cases to run (default 300)")
    ap.add_argument("--seconds", type=float, default=0, help="stop starting cases after S seconds")
    ap.add_argument("--seed", default="1", help="RNG seed (a case is a function of seed and index)")
    ap.add_argument("--first", type=int, default=0, help="index of the first case (default 0)")
    ap.add_argument("--case", type=int, action="append", help="run only this case index (repeatable)")
    ap.add_argument("--only", choices=["mutation", "signal", "concurrent", "write_failure", "resource", "diff", "farm"],
                    help="draw only this kind of case")
    ap.add_argument("--volskin", default=os.path.join(ROOT, "build", "bin", "volskin"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per command (default 20)")
    ap.add_argument("--mem-mb", type=int, default=4096, help="RLIMIT_AS of each command (default 4096)")
    ap.add_argument("--max-rss-mb", type=int, default=1024,
                    help="peak RSS above which a small input (< 1 MiB) is a 'memory' failure (default 1024)")
    ap.add_argument("--max-seconds", type=float, default=10.0,
                    help="seconds above which a small input is a 'slow' failure (default 10)")
    ap.add_argument("--max-message", type=int, default=400, help="longest error message accepted, bytes")
    ap.add_argument("--handler-grace", type=float, default=0.2,
                    help="a signal sent this soon after the start, before the process installed its handler, may kill "
                         "it (the dynamic loader runs first); later it is a failure (default 0.2 s)")
    ap.add_argument("--big-file-mb", type=int, default=1100, help="size of the (sparse) huge-file case")
    ap.add_argument("--no-diff", action="store_true", help="no volskin diff cases")
    ap.add_argument("--replay", metavar="DIR", help="run the reproducers listed in DIR/cases.json instead of fuzzing")
    ap.add_argument("--match", metavar="REGEX", help="with --replay: only the reproducers whose name matches")
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "fuzz_mutate"))
    ap.add_argument("--keep", action="store_true", help="keep every case folder (default: only failures are saved)")
    ap.add_argument("--keep-per-class", type=int, default=5, help="reproducers saved per failure class")
    opts = ap.parse_args()
    # A shell starts background jobs with SIGINT ignored, and an ignored signal stays ignored across
    # exec: volskin would then survive a SIGINT during loading. A handled signal is reset by exec.
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    opts.volskin = os.path.abspath(opts.volskin)
    if not os.access(opts.volskin, os.X_OK):
        print("fuzz_mutate: no volskin at %s (build it or pass --volskin)" % opts.volskin, file=sys.stderr)
        return 2
    opts.out = os.path.abspath(opts.out)
    opts.work = os.path.join(opts.out, "work")
    os.makedirs(opts.work, exist_ok=True)
    if opts.replay:
        return replay(opts)
    seeds = find_seeds()
    if not seeds:
        print("fuzz_mutate: no seed files", file=sys.stderr)
        return 2
    opts.diff_base = None if opts.no_diff else make_diff_base(opts)
    indices = opts.case if opts.case else range(opts.first, opts.first + opts.cases)
    print("fuzz_mutate: %d seeds, seed %r, %s cases, %d jobs, volskin %s"
          % (len(seeds), opts.seed, len(indices), opts.jobs, opts.volskin), flush=True)

    start = time.monotonic()
    stats = {"cases": 0, "kinds": {}, "exit": {}, "failing_cases": 0}
    classes, sigs, counts = {}, {}, {}
    lock = threading.Lock()

    def done(case):
        with lock:
            stats["cases"] += 1
            stats["kinds"][case.kind] = stats["kinds"].get(case.kind, 0) + 1
            for tag, r in case.runs:
                key = "%s %s" % (tag.rstrip("01"), ("signal " + signal.Signals(r.signal).name) if r.signal
                                 else "timeout" if r.timed_out else "exit %s" % r.code)
                stats["exit"][key] = stats["exit"].get(key, 0) + 1
            if case.failures:
                stats["failing_cases"] += 1
                save_failure(case, opts, counts)
                for cls, detail in case.failures:
                    classes.setdefault(cls, []).append(case.index)
                    s = signature(cls, detail)
                    if cls in ("timeout", "memory", "slow", "signal"):
                        s += " {%s}" % what_was_done(case)
                    sigs.setdefault(s, [0, case.index, detail, case.notes])
                    sigs[s][0] += 1
            if not opts.keep:
                shutil.rmtree(case.dir, ignore_errors=True)
            if stats["cases"] % 50 == 0:
                print("  %d cases, %d failing, %.0f s" % (stats["cases"], stats["failing_cases"],
                                                          time.monotonic() - start), flush=True)

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, opts.jobs)) as pool:
        pending = set()
        it = iter(indices)
        while True:
            while len(pending) < 2 * max(1, opts.jobs):
                if opts.seconds and time.monotonic() - start > opts.seconds:
                    break
                i = next(it, None)
                if i is None:
                    break
                pending.add(pool.submit(Case(i, opts, seeds).execute))
            if not pending:
                break
            finished, pending = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for f in finished:
                done(f.result())

    elapsed = time.monotonic() - start
    lines = ["", "fuzz_mutate summary: seed %r, %d cases in %.0f s, %d failing"
             % (opts.seed, stats["cases"], elapsed, stats["failing_cases"]), "",
             "case kinds: " + ", ".join("%s %d" % kv for kv in sorted(stats["kinds"].items())), "",
             "%-40s %7s" % ("command result", "count")]
    lines += ["%-40s %7d" % kv for kv in sorted(stats["exit"].items())]
    lines += ["", "%-28s %7s  %s" % ("failure class", "cases", "first cases")]
    lines += ["%-28s %7d  %s" % (c, len(v), " ".join(map(str, v[:6]))) for c, v in sorted(classes.items())]
    lines += ["", "distinct failures (class: message pattern) -- count, first case, detail:"]
    for s, (n, first, detail, notes) in sorted(sigs.items()):
        lines.append("  [%d] %s" % (n, s))
        lines.append("        case %d: %s | %s" % (first, detail[:200], "; ".join(notes)[:300]))
    if classes:
        lines.append("\nreproducers: %s" % os.path.join(opts.out, "failures"))
    text = "\n".join(lines) + "\n"
    print(text)
    with open(os.path.join(opts.out, "summary.txt"), "w") as f:
        f.write(text)
    with open(os.path.join(opts.out, "summary.json"), "w") as f:
        json.dump({"seed": opts.seed, "stats": stats, "classes": classes,
                   "signatures": {s: {"count": v[0], "first_case": v[1], "detail": v[2], "notes": v[3]}
                                  for s, v in sigs.items()}}, f, indent=1)
    return 1 if classes else 0


if __name__ == "__main__":
    sys.exit(main())
