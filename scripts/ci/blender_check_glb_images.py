# Imports a .glb into Blender headless and checks that every image it refers
# to loaded (pixels read, from the file beside it when the uri is relative).
#
#   blender -b --factory-startup --python scripts/ci/blender_check_glb_images.py -- FILE.glb
#
# Prints one line per image; exits 1 when one did not load or there is none.
import sys

import bpy
import numpy

# Blender 3.4's glTF importer uses numpy.bool, which Debian 12's numpy (1.24) removed.
numpy.bool = bool

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
images = list(bpy.data.images)
ok = bool(images)
for im in images:
    loaded = im.size[0] > 0 and im.size[1] > 0 and im.has_data
    print(f"blender_check_glb_images: {im.name} {im.filepath} {im.size[0]}x{im.size[1]} "
          f"{'loaded' if loaded else 'NOT LOADED'}")
    ok = ok and loaded
if not images:
    print("blender_check_glb_images: no image in " + path)
sys.exit(0 if ok else 1)
