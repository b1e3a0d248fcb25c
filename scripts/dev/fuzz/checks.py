"""What a volskin run must leave behind: OBJ frames with finite vertices, valid glb containers with
finite float accessors, a volume.csv with the right header and one row per frame, no temporary
files, frame files that form a prefix; and the hashes that show an input folder unchanged."""
import array
import hashlib
import math
import os
import re
import stat
import sys

from .gltf_doc import TYPE_COMPONENTS, parse_glb, strict_json

REPORT_HEADER = ("frame,time,rest_volume,target_volume,skinned_volume,corrected_volume,skinned_drift,"
                 "corrected_drift,exact_volume,exact_drift,max_displacement,rms_displacement,exact_method")
EXACT_METHODS = ("", "fast", "fast+cgal", "cgal")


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


def first_line(msg):
    """The message's first line that is not a warning or a note, for reports."""
    for line in msg.splitlines():
        line = line.strip()
        if line and not line.startswith(("warning:", "note:")):
            return line[:300]
    return "(no message)"
