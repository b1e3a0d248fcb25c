# Blender's own skinning of a glTF character as OBJ frames, to compare with
# volskin's bakes (scripts/tools/render_compare.py needs the same vertices, in the
# same order: the importer keeps glTF's vertices when it does not merge them).
#
#   blender -b --factory-startup --python scripts/tools/blender_dqs_frames.py -- FILE.glb OUT_DIR \
#       [--animation NAME] [--fps 30] [--frames 0,12,30] [--lbs]
#
# Writes OUT_DIR/frame_NNNN.obj (frame NNNN at time start + NNNN / fps, as
# volskin bake numbers them), with the armature modifier's "Preserve Volume"
# (dual quaternions) unless --lbs. Coordinates are glTF's (Y up).
import argparse
import os
import sys

import bpy
import numpy

numpy.bool = bool  # Blender 3.4's glTF importer uses numpy.bool, which numpy 1.24 removed

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser(prog="blender_dqs_frames.py")
ap.add_argument("input")
ap.add_argument("out")
ap.add_argument("--animation")
ap.add_argument("--fps", type=float, default=30)
ap.add_argument("--frames", help="comma-separated frame numbers (default: every frame of the clip)")
ap.add_argument("--lbs", action="store_true", help="linear blend skinning instead of dual quaternions")
args = ap.parse_args(argv)

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps, scene.render.fps_base = 1000, 1.0  # keys land on milliseconds: subframes stay small
bpy.ops.import_scene.gltf(filepath=args.input, merge_vertices=False)
meshes = [o for o in scene.objects if o.type == "MESH" and any(m.type == "ARMATURE" for m in o.modifiers)]
if not meshes:
    sys.exit("blender_dqs_frames: no mesh deformed by an armature in " + args.input)
for o in meshes:
    for m in o.modifiers:
        if m.type == "ARMATURE":
            m.use_deform_preserve_volume = not args.lbs
actions = list(bpy.data.actions)
action = next((a for a in actions if args.animation and args.animation in a.name), actions[0] if actions else None)
if action:
    for o in scene.objects:
        if o.type == "ARMATURE" and o.animation_data:
            o.animation_data.action = action
start, end = action.frame_range if action else (0, 0)
blender_fps = scene.render.fps / scene.render.fps_base
first_time, last_time = start / blender_fps, end / blender_fps
count = int(round((last_time - first_time) * args.fps)) + 1
frames = [int(k) for k in args.frames.split(",")] if args.frames else range(count)
os.makedirs(args.out, exist_ok=True)
for k in frames:
    f = (first_time + k / args.fps) * blender_fps
    scene.frame_set(int(f), subframe=f - int(f))
    print("blender_dqs_frames: frame %d at t = %.6f s (Blender frame %.4f)" % (k, f / blender_fps, f))
    bpy.ops.object.select_all(action="DESELECT")
    for o in meshes:
        o.select_set(True)
    bpy.ops.export_scene.obj(filepath=os.path.join(args.out, "frame_%04d.obj" % k), use_selection=True,
                             use_mesh_modifiers=True, use_normals=False, use_uvs=False, use_materials=False,
                             use_triangles=True, keep_vertex_order=True, axis_forward="-Z", axis_up="Y")
print("blender_dqs_frames: %d frames of %s into %s" % (len(frames), action.name if action else "the rest pose", args.out))
