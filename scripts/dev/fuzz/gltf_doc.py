"""glTF containers in editable form: GLB parse/build, the Doc a mutation edits (JSON tree, binary
buffers, side files), raw JSON values, JSON path helpers and the binary view of an accessor."""
import base64
import json
import math
import os
import struct
from urllib.parse import unquote

GLB_MAGIC = b"glTF"
CHUNK_JSON = 0x4E4F534A
CHUNK_BIN = 0x004E4942
COMPONENT_SIZE = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
COMPONENT_FMT = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}
TYPE_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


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
                self._load_resource(key, i, b.get("uri") if isinstance(b, dict) else None)
        self.raw = {}
        self.post = []        # byte-level edits applied after serialisation: f(bytes, rng) -> bytes
        self.post_rng = None
        self.notes = []       # what was done, for the reproducer

    def _load_resource(self, key, i, uri):
        """Reads buffer or image i: a side file next to the seed, a data: uri or the GLB's BIN chunk."""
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
    rel = os.path.normpath(unquote(uri))
    if rel.startswith("..") or os.path.isabs(rel):
        return None
    return rel



# -- JSON tree helpers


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


# -- the binary view of an accessor (for mutations that edit buffer data)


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
