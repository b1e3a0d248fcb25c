"""The rest positions of the skinned mesh in a glb, in volskin's vertex order
(the skinned nodes in node order, each mesh's primitives in order), read with
the standard library and numpy only."""
import json
import struct

import numpy as np

_COMPONENTS = {5126: np.float32}


def _accessor(doc, binary, index):
    acc = doc["accessors"][index]
    if acc.get("componentType") != 5126 or acc.get("type") != "VEC3" or "sparse" in acc:
        raise ValueError(f"accessors[{index}]: POSITION is not a dense float VEC3")
    view = doc["bufferViews"][acc["bufferView"]]
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    stride = view.get("byteStride", 12)
    raw = np.frombuffer(binary, dtype=np.uint8, count=stride * (acc["count"] - 1) + 12, offset=start)
    rows = np.lib.stride_tricks.as_strided(raw, shape=(acc["count"], 12), strides=(stride, 1))
    return np.ascontiguousarray(rows).view(np.float32).reshape(-1, 3)


def rest_positions(path):
    """N x 3 float32 rest positions of every skinned primitive, in order."""
    with open(path, "rb") as f:
        data = f.read()
    magic, _, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF":
        raise ValueError(f"{path}: not a glb")
    json_len, _ = struct.unpack_from("<II", data, 12)
    doc = json.loads(data[20:20 + json_len])
    offset = 20 + json_len
    bin_len, _ = struct.unpack_from("<II", data, offset)
    binary = data[offset + 8:offset + 8 + bin_len]
    parts = []
    for node in doc.get("nodes", []):
        if "mesh" in node and "skin" in node:
            for prim in doc["meshes"][node["mesh"]]["primitives"]:
                parts.append(_accessor(doc, binary, prim["attributes"]["POSITION"]))
    if not parts:
        raise ValueError(f"{path}: no skinned mesh")
    return np.concatenate(parts)
