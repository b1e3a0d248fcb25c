"""Renders the add-on's result for the README (Blender cannot draw its UI in
background mode: bpy.ops.screen.screenshot's poll fails without a window):

    PYTHONPATH=build/python blender -b --factory-startup --python blender/render_example.py -- docs/img/blender_addon_arm.png

The test's bent arm at 90 degrees, baked through the add-on: plain linear
blend skinning (left, Blender's Armature modifier) and volskin's corrected copy
(right), rendered with Cycles on the CPU."""
import math
import pathlib
import sys

import bpy
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path[:0] = [str(HERE / "tests"), str(HERE)]
import bent_arm  # noqa: E402
import volskin_addon  # noqa: E402

out = sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else str(HERE.parent / "docs/img/blender_addon_arm.png")
if not hasattr(np, "bool"):
    np.bool = bool
volskin_addon.register()
arm, rig = bent_arm.build()
assert bpy.ops.object.volskin_bake() == {"FINISHED"}
copy = bpy.data.objects["arm_volskin"]
for o in (arm, copy):
    bpy.context.view_layer.objects.active = o
    bpy.ops.object.shade_smooth()
copy.location.x = 1.6  # beside the original
scene = bpy.context.scene
scene.frame_set(25)
for o, colour in ((arm, (0.8, 0.35, 0.25, 1)), (copy, (0.25, 0.5, 0.8, 1))):
    mat = bpy.data.materials.new(o.name + "_mat")
    mat.diffuse_color = colour
    mat.use_nodes = True
    mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = colour
    o.data.materials.append(mat)
cam = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(cam)
cam.location = (1.42, 0.45, 4.2)
cam.rotation_euler = (0, 0, 0)
cam.data.type = "ORTHO"
cam.data.ortho_scale = 3.3
scene.camera = cam
sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
sun.data.energy = 4
sun.rotation_euler = (math.radians(30), math.radians(20), 0)
scene.collection.objects.link(sun)
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 48
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y = 720, 360
scene.render.filepath = out
bpy.ops.render.render(write_still=True)
print("wrote", out)
