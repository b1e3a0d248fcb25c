# Blender's armature evaluation per frame, for scripts/tools/bench.sh: imports a glTF
# character, then sets every frame of its animation and evaluates the
# dependency graph (the armature modifier deforms the mesh), writing nothing.
#
#   blender -b -t 1 --factory-startup --python scripts/tools/blender_eval.py -- FILE.glb [FRAMES]
#
# Prints one line: "blender_eval: <vertices> vertices, <frames> frames, <ms> ms/frame
# wall, <ms> ms/frame cpu (median of 3 passes...)". FRAMES (default: the clip's frames at the scene rate)
# caps how many are evaluated. Import time is not counted.
import statistics
import sys
import time

import bpy
import numpy

# Blender 3.4's glTF importer uses numpy.bool, which Debian 12's numpy (1.24) removed.
numpy.bool = bool

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if not argv:
    sys.exit("usage: blender -b --python blender_eval.py -- FILE.glb [FRAMES]")
path = argv[0]

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
scene = bpy.context.scene
meshes = [o for o in scene.objects if o.type == "MESH" and any(m.type == "ARMATURE" for m in o.modifiers)]
if not meshes:
    sys.exit("blender_eval: no mesh deformed by an armature in " + path)
vertices = sum(len(o.data.vertices) for o in meshes)
# Input normals become custom split normals, which Blender recomputes every
# frame (~15x the armature deform at 100k vertices): left out, so that what is
# timed is the armature evaluation itself.
custom = [o.name for o in meshes if o.data.use_auto_smooth]
for o in meshes:
    o.data.use_auto_smooth = False
first, last = scene.frame_start, scene.frame_end
for o in scene.objects:
    if o.animation_data and o.animation_data.action:
        lo, hi = o.animation_data.action.frame_range
        first, last = int(lo), max(int(hi), int(lo) + 1)
frames = list(range(first, last + 1))
if len(argv) > 1:
    frames = frames[: int(argv[1])]


def one_pass():
    """Seconds per frame: (wall clock, process CPU time)."""
    wall, cpu = time.perf_counter(), time.process_time()
    for f in frames:
        scene.frame_set(f)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        for o in meshes:
            # The evaluated (deformed) mesh: reading a coordinate makes sure it exists.
            o.evaluated_get(depsgraph).data.vertices[0].co.x
    n = len(frames)
    return (time.perf_counter() - wall) / n, (time.process_time() - cpu) / n


one_pass()  # warm-up
passes = [one_pass() for _ in range(3)]
wall = statistics.median(p[0] for p in passes)
cpu = statistics.median(p[1] for p in passes)
note = f"; custom split normals turned off on {len(custom)} meshes" if custom else ""
print(f"blender_eval: {vertices} vertices, {len(frames)} frames, {wall * 1e3:.2f} ms/frame wall, "
      f"{cpu * 1e3:.2f} ms/frame cpu (median of 3 passes{note})")
