"""Byte-level mutations: edits of the serialised file (truncated JSON text, flipped / inserted /
deleted bytes) and of the GLB container (header fields, chunk lengths and types, byte flips by
region, truncation, garbage appended, the BIN chunk dropped). They run after serialisation with the
document's post_rng, so they see the bytes the other mutations produced."""
import struct

from .gltf_doc import CHUNK_BIN, CHUNK_JSON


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


# -- GLB-level mutations (applied to the serialised container)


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

