# Imports a volskin rig (--format rig: the input rig with the correction as
# morph targets) into Blender and plays its corrected clip.
#
#   blender --python scripts/tools/blender/import_rig.py -- RIG.glb [OUT.blend]
#   blender -b --factory-startup --python scripts/tools/blender/import_rig.py -- RIG.glb OUT.blend
#
# Works on Debian 12's Blender 3.4 (numpy shim in volskin_blender.py). Prints one
# line per mesh: its name, vertices, shape keys; and the scene's frame range.
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import volskin_blender as vb  # noqa: E402  (the numpy shim first)

import bpy  # noqa: E402


def import_rig(path):
    vb.start_empty()
    bpy.ops.import_scene.gltf(filepath=os.path.abspath(path))
    scene = bpy.context.scene
    # The importer sets the range from the animations; the corrected clip is the active action.
    for o in vb.mesh_objects():
        keys = o.data.shape_keys.key_blocks if o.data.shape_keys else []
        print("import_rig: mesh %s: %d vertices, %d shape keys" % (o.name, len(o.data.vertices), len(keys)))
    print("import_rig: frames %d-%d at %g fps" % (scene.frame_start, scene.frame_end, scene.render.fps))
    return vb.mesh_objects()


if __name__ == "__main__":
    a = vb.args("blender --python import_rig.py -- RIG.glb [OUT.blend]", 1, 2)
    import_rig(a[0])
    vb.save(a[1] if len(a) > 1 else "")
