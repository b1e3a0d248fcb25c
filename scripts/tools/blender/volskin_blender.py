# What the recipes share: the numpy shim, the arguments after "--", and saving.
# Blender 3.4's glTF importer uses numpy.bool, which Debian 12's numpy (1.24)
# removed: importing this module puts it back before any import runs.
import os
import sys

import bpy
import numpy

numpy.bool = bool


def args(usage, least, most):
    """The script's arguments (after "--"); exits with `usage` when too few or many."""
    a = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if not least <= len(a) <= most:
        sys.exit("usage: " + usage)
    return a


def start_empty():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def save(path):
    """Saves the scene as a .blend when `path` is given (else it stays in memory)."""
    if path:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(path))
        print("saved", path)


def mesh_objects():
    return sorted((o for o in bpy.context.scene.objects if o.type == "MESH"), key=lambda o: o.name)


def evaluated_positions(obj, frame):
    """Object-space vertex positions of `obj` at scene frame `frame`, modifiers applied."""
    bpy.context.scene.frame_set(frame)
    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    return [tuple(v.co) for v in ev.data.vertices]
