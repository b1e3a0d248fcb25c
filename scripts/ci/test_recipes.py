# Checks the recipes inside Blender (run by test_recipes.sh):
#   blender -b --factory-startup --python-exit-code 1 --python test_recipes.py -- cache CACHE OBJ_FOLDER
#   ... -- frames BAKE_FOLDER OBJ_FOLDER
#   ... -- rig RIG.glb OBJ_FOLDER
# Compares the evaluated mesh at scene frames 1, the middle and the last with
# the OBJ bake's frame files (scene frame f = file f - 1), vertex for vertex.
import glob
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "blender"))
import volskin_blender as vb  # noqa: E402

import numpy as np  # noqa: E402


def obj_positions(path):
    with open(path) as f:
        return np.array([[float(x) for x in line.split()[1:4]] for line in f if line.startswith("v ")], dtype=np.float64)


def obj_frames(folder):
    files = sorted(glob.glob(os.path.join(folder, "frame_*.obj")))
    if not files:
        sys.exit("test_recipes: no OBJ frames in " + folder)
    return files


def compare(label, got, want, tolerance):
    got = np.array(got, dtype=np.float64)
    if got.shape != want.shape:
        sys.exit("test_recipes: %s: %s vertices, the OBJ frame has %s" % (label, got.shape, want.shape))
    diff = np.abs(got - want).max()
    scale = max(1.0, np.abs(want).max())
    print("test_recipes: %s: max |difference| %.3g (scale %.3g)" % (label, diff, scale))
    if not diff <= tolerance * scale:
        sys.exit("test_recipes: %s: differs by %g, more than %g" % (label, diff, tolerance * scale))


def check_frames(label, objects, files, tolerance, from_gltf=False):
    for f in sorted({1, (len(files) + 1) // 2, len(files)}):
        got = []
        for o in objects:
            co = vb.evaluated_positions(o, f)
            if from_gltf:  # the glTF importer turns the mesh data Z-up: (x, y, z) -> (x, -z, y)
                co = [(x, z, -y) for x, y, z in co]
            got.extend(co)
        # float32 level: Blender keeps float32 coordinates.
        compare("%s frame %d" % (label, f), got, obj_positions(files[f - 1]).astype(np.float32), tolerance)


def rig_target_count(path):
    """The morph targets of the meshes the rig's nodes use (its GLB's JSON chunk)."""
    import json
    import struct
    with open(path, "rb") as f:
        data = f.read()
    length = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + length])
    used = {n["mesh"] for n in doc.get("nodes", []) if "mesh" in n}
    return sum(len(doc["meshes"][m]["primitives"][0].get("targets", [])) for m in used)


def main():
    a = vb.args("test_recipes.py -- cache|frames|rig INPUT OBJ_FOLDER", 3, 3)
    mode, path, folder = a
    files = obj_frames(folder)
    if mode == "cache":
        import apply_point_cache
        obj = apply_point_cache.apply_point_cache(path)
        check_frames(os.path.basename(path), [obj], files, 0.0)
    elif mode == "frames":
        import import_frames
        bases = import_frames.import_frames(path)
        gltf = not glob.glob(os.path.join(path, "frame_*.obj"))
        check_frames("frames of " + os.path.basename(path), bases, files, 1e-6, from_gltf=gltf)
    elif mode == "rig":
        import import_rig
        meshes = import_rig.import_rig(path)
        keys = sum(len(o.data.shape_keys.key_blocks) - 1 for o in meshes if o.data.shape_keys)
        # One shape key per morph target of each mesh (a frame with nothing to
        # correct has no target of its own, equal frames share one).
        want = rig_target_count(path)
        if keys != want or want == 0:
            sys.exit("test_recipes: the rig has %d shape keys for %d morph targets" % (keys, want))
        print("test_recipes: rig: %d shape keys" % keys)
    else:
        sys.exit("test_recipes: unknown mode " + mode)


main()
