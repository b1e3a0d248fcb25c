# Applies a volskin point cache (--format pc2 / mdd) in Blender: imports the
# mesh it applies to (mesh.obj, the rest pose in the cache's vertex order) and
# adds a Mesh Cache modifier reading the cache; scene frame 1 is the cache's
# first frame, the scene's rate the bake's (FPS, default 30).
#
#   blender --python scripts/tools/blender/apply_point_cache.py -- BAKE_FOLDER/mesh.pc2 [FPS] [OUT.blend]
#   blender --python scripts/tools/blender/apply_point_cache.py -- BAKE_FOLDER/mesh.mdd [FPS] [OUT.blend]
#
# By hand: File > Import > Wavefront (.obj) mesh.obj (Blender's defaults), then
# Add Modifier > Mesh Cache, format PC2 or MDD, the file, Frame Start 1. The mesh
# keeps the file's coordinates (the importer's Y-up to Z-up turn is the
# object's rotation), so the modifier needs no axis change: baked with
# --up y (default) the turn stands the character up; with --up z import with
# Up Z, Forward Y. Works on Debian 12's Blender 3.4 (numpy shim in
# volskin_blender.py).
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import volskin_blender as vb  # noqa: E402  (the numpy shim first)

import bpy  # noqa: E402


def z_up(mesh_path):
    with open(mesh_path) as f:
        return " up z" in f.readline()


def apply_point_cache(cache, fps=30):
    cache = os.path.abspath(cache)
    kind = os.path.splitext(cache)[1][1:].upper()
    if kind not in ("PC2", "MDD"):
        sys.exit("apply_point_cache: " + cache + " is neither .pc2 nor .mdd")
    mesh = os.path.join(os.path.dirname(cache), "mesh.obj")
    vb.start_empty()
    if z_up(mesh):
        bpy.ops.wm.obj_import(filepath=mesh, forward_axis="Y", up_axis="Z")
    else:
        bpy.ops.wm.obj_import(filepath=mesh)
    objects = vb.mesh_objects()
    if len(objects) != 1:
        sys.exit("apply_point_cache: %s made %d objects, not one" % (mesh, len(objects)))
    obj = objects[0]
    mod = obj.modifiers.new("volskin cache", "MESH_CACHE")
    mod.cache_format = kind
    mod.filepath = cache
    mod.frame_start = 1  # scene frame 1 reads the cache's first frame
    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    scene.frame_start, scene.frame_end = 1, 1 + cache_frames(cache, kind) - 1
    print("apply_point_cache: %s on %s (%d vertices), frames %d-%d" % (os.path.basename(cache), obj.name,
          len(obj.data.vertices), scene.frame_start, scene.frame_end))
    return obj


def cache_frames(path, kind):
    import struct
    with open(path, "rb") as f:
        head = f.read(32)
    return struct.unpack("<i", head[28:32])[0] if kind == "PC2" else struct.unpack(">i", head[0:4])[0]


if __name__ == "__main__":
    a = vb.args("blender --python apply_point_cache.py -- CACHE.pc2|CACHE.mdd [FPS] [OUT.blend]", 1, 3)
    apply_point_cache(a[0], float(a[1]) if len(a) > 1 else 30)
    vb.save(a[2] if len(a) > 2 else "")
