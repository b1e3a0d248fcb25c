"""Export a rigged character from Blender with a painted volskin weight.

Paint where the correction may move the surface as a vertex group (Weight
Paint mode: 1 = gives, fatty; 0 = stays, bone), then run

  blender -b scene.blend --python scripts/tools/blender_export_gamma.py -- OUT.glb [--group volskin_gamma]
  blender -b --python scripts/tools/blender_export_gamma.py -- OUT.glb --import character.glb  # (testing)

It copies the group's weights into a float point attribute of every mesh that
has the group and exports a .glb with the glTF exporter's "Attributes" option,
so the file carries them as the vertex attribute _VOLSKIN_GAMMA, which
`volskin bake --weighting attribute` (or `joint*attribute`) reads by default.
A vertex outside the group gets 0.

Blender's exporter names custom attributes differently by version: 3.4 (Debian
12's, tested) exports an attribute named `volskin_gamma` as `_VOLSKIN_GAMMA`
(an underscore and upper case); newer ones export only attributes whose name
starts with `_`, under that name (untested here). The script picks the name by
version.
"""
import sys

import bpy

try:  # Debian's Blender 3.4 glTF importer uses np.bool, which numpy >= 1.24 removed
    import warnings
    import numpy as np
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if not hasattr(np, "bool"):
            np.bool = bool
except ImportError:
    pass


def main(argv):
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    if not args:
        print(__doc__)
        return 2
    out, group, source = args[0], "volskin_gamma", None
    if "--group" in args:
        group = args[args.index("--group") + 1]
    if "--import" in args:
        source = args[args.index("--import") + 1]
        bpy.ops.wm.read_factory_settings(use_empty=True)
        bpy.ops.import_scene.gltf(filepath=source)
    name = "_VOLSKIN_GAMMA" if bpy.app.version >= (3, 6, 0) else "volskin_gamma"
    painted = 0
    for ob in bpy.data.objects:
        if ob.type != "MESH" or group not in ob.vertex_groups:
            continue
        index = ob.vertex_groups[group].index
        me = ob.data
        if name in me.attributes:
            me.attributes.remove(me.attributes[name])
        attr = me.attributes.new(name, "FLOAT", "POINT")
        for v in me.vertices:
            attr.data[v.index].value = next((g.weight for g in v.groups if g.group == index), 0.0)
        painted += 1
    if not painted:
        print("blender_export_gamma: no mesh has a vertex group named '%s'" % group, file=sys.stderr)
        return 2
    bpy.ops.export_scene.gltf(filepath=out, export_format="GLB", export_attributes=True)
    print("blender_export_gamma: %d mesh(es) painted from '%s', wrote %s" % (painted, group, out))
    return 0


if __name__ == "__main__":
    code = main(sys.argv)
    if code:
        sys.exit(code)
