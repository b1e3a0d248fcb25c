# Imports a volskin frame sequence (--format obj: frame_NNNN.obj, or --format
# glb: frame_NNNN.glb) as one animated mesh per object: the first frame is the
# mesh, every frame a shape key switched on at its own scene frame (scene frame
# 1 = the first file; the scene's rate is FPS, default 30, the bake's --fps).
#
#   blender --python scripts/tools/blender/import_frames.py -- BAKE_FOLDER [FPS] [OUT.blend]
#
# Works on Debian 12's Blender 3.4 (numpy shim in volskin_blender.py). OBJ frames
# keep their axes: the importer's Y-up to Z-up turn goes on the object.
import glob
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import volskin_blender as vb  # noqa: E402  (the numpy shim first)

import bpy  # noqa: E402


def frame_files(folder):
    files = sorted(glob.glob(os.path.join(folder, "frame_*.obj"))) or sorted(glob.glob(os.path.join(folder, "frame_*.glb")))
    if not files:
        sys.exit("import_frames: no frame_NNNN.obj or frame_NNNN.glb in " + folder)
    return files


def import_file(path):
    """The mesh objects one frame file makes, by name."""
    before = set(bpy.context.scene.objects)
    if path.endswith(".obj"):
        bpy.ops.wm.obj_import(filepath=path)
    else:
        bpy.ops.import_scene.gltf(filepath=path)
    return sorted((o for o in bpy.context.scene.objects if o not in before and o.type == "MESH"), key=lambda o: o.name)


def add_frame(bases, objects, frame):
    """Frame `frame`'s positions as a shape key of each base, keyed on at that frame only."""
    for base, o in zip(bases, objects):
        key = base.shape_key_add(name="frame_%d" % frame, from_mix=False)
        key.data.foreach_set("co", [c for v in o.data.vertices for c in v.co])
        for f, value in ((frame - 1, 0.0), (frame, 1.0), (frame + 1, 0.0)):
            key.value = value
            key.keyframe_insert("value", frame=f)
        key.value = 0.0


def import_frames(folder, fps=30):
    vb.start_empty()
    files = frame_files(folder)
    bases = import_file(files[0])
    for b in bases:
        b.shape_key_add(name="Basis", from_mix=False)
        b.data.shape_keys.use_relative = True
    for i, path in enumerate(files):
        objects = import_file(path)
        if [len(o.data.vertices) for o in objects] != [len(b.data.vertices) for b in bases]:
            sys.exit("import_frames: %s has other meshes than %s" % (path, files[0]))
        add_frame(bases, objects, i + 1)
        for o in objects:
            bpy.data.objects.remove(o, do_unlink=True)
    scene = bpy.context.scene
    scene.render.fps = int(round(fps))
    scene.frame_start, scene.frame_end = 1, len(files)
    print("import_frames: %d frames, %d meshes from %s" % (len(files), len(bases), folder))
    return bases


if __name__ == "__main__":
    a = vb.args("blender --python import_frames.py -- BAKE_FOLDER [FPS] [OUT.blend]", 1, 3)
    import_frames(a[0], float(a[1]) if len(a) > 1 else 30)
    vb.save(a[2] if len(a) > 2 else "")
