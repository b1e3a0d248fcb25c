"""The mutations of a seed document: f(doc, rng) -> a description, or None when it does not apply
(JSON field replacements, accessor / bufferView / sparse / TRS / skin / animation-key / uri edits,
binary buffer edits; the byte-level and GLB ones are in byte_mutations), and `mutate`, which draws
one to five of them. The draws are a pure function of the rng: the same seed gives the same case."""
import base64
import json
import math
import random
import struct

from .byte_mutations import (g_append, g_chunk_length, g_drop_bin, g_flip_region, g_header, g_truncate, glb_edit,
                             m_glb_bytelength0, m_text_bytes, m_truncate_text)
from .gltf_doc import (COMPONENT_FMT, COMPONENT_SIZE, Raw, accessor_layout, accessor_uses, all_paths, get_at,
                       path_text, read_floats, set_at, write_floats)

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


def int_near(rng, n):
    base = n if isinstance(n, int) else 0
    return rng.choice([0, 1, -1, base + 1, base - 1, base * 2, base + 4096, 2 ** 25, 2 ** 26, 2 ** 31 - 1,
                       2 ** 31, 2 ** 32, 2 ** 32 + base, 2 ** 53, 1.5, "8"])


# -- JSON and binary-data mutations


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

# The mutations and their weights; the order and the weights make the draw, so a change here
# changes what every seed gives.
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

