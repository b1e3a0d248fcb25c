"""volskin for Blender: "Bake constant volume" on an armature-deformed mesh.

The mesh and its armature's action are exported with Blender's own glTF
exporter to a temporary folder, volskin corrects every frame so that each
closed part keeps its rest volume, and the result comes back as a copy of the
mesh with one shape key per frame, keyed to the frame (the original is left
untouched). docs/PYTHON_BLENDER.md, "Blender add-on".
"""
bl_info = {
    "name": "volskin: constant-volume skinning",
    "author": "volskin",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport > Object > Bake constant volume; Sidebar > volskin",
    "description": "Bakes an armature-deformed mesh so that its closed parts keep their volume",
    "category": "Animation",
}

import os
import tempfile

import bpy
import numpy as np

from . import gltf_rest, run_volskin


def _armature_of(obj):
    for m in obj.modifiers:
        if m.type == "ARMATURE" and m.object is not None:
            return m.object
    return None


def _action_of(arm):
    return arm.animation_data.action if arm and arm.animation_data else None


def export_glb(context, obj, arm, path):
    """obj and arm (only) exported by Blender's glTF exporter."""
    if not hasattr(np, "bool"):  # Blender 3.4's exporter uses np.bool, gone from numpy 1.24
        np.bool = bool
    selected = list(context.selected_objects)
    active = context.view_layer.objects.active
    try:
        for o in selected:
            o.select_set(False)
        obj.select_set(True)
        arm.select_set(True)
        context.view_layer.objects.active = obj
        bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", use_selection=True, export_animations=True,
                                  export_skins=True, export_morph=False, export_apply=False, export_yup=True,
                                  export_materials="NONE", export_nla_strips=True, export_force_sampling=True)
    finally:
        obj.select_set(False)
        arm.select_set(False)
        for o in selected:
            o.select_set(True)
        context.view_layer.objects.active = active


def vertex_map(obj, glb):
    """For each Blender vertex, a glTF vertex at the same rest position."""
    co = np.empty(len(obj.data.vertices) * 3, dtype=np.float32)
    obj.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    gltf = gltf_rest.rest_positions(glb)
    index = {tuple(p): i for i, p in enumerate(np.stack([gltf[:, 0], -gltf[:, 2], gltf[:, 1]], axis=1).tolist())}
    try:
        return np.array([index[tuple(p)] for p in co.tolist()], dtype=np.int64)
    except KeyError:
        raise run_volskin.VolskinError(
            "the exported glTF's vertices do not match the mesh's (a modifier before the Armature one?)") from None


def add_shape_keys(context, obj, frames, blender_frames, vmap):
    """A copy of obj without its armature, one shape key per frame keyed to it."""
    copy = obj.copy()
    copy.data = obj.data.copy()
    copy.name = obj.name + "_volskin"
    for m in [m for m in copy.modifiers if m.type == "ARMATURE"]:
        copy.modifiers.remove(m)
    copy.parent = None
    copy.matrix_world.identity()
    obj.users_collection[0].objects.link(copy)
    if copy.data.shape_keys:
        copy.shape_key_clear()
    copy.shape_key_add(name="Basis", from_mix=False)
    keys = copy.data.shape_keys
    keys.use_relative = True
    action = bpy.data.actions.new(copy.name + "_frames")
    keys.animation_data_create().action = action
    for f, positions in zip(blender_frames, frames):
        key = copy.shape_key_add(name="volskin_%04d" % f, from_mix=False)
        p = positions[vmap]
        key.data.foreach_set("co", np.stack([p[:, 0], -p[:, 2], p[:, 1]], axis=1).astype(np.float32).ravel())
        curve = action.fcurves.new(data_path='key_blocks["%s"].value' % key.name)
        curve.keyframe_points.add(3)
        curve.keyframe_points.foreach_set("co", [f - 1, 0.0, f, 1.0, f + 1, 0.0])
        for kp in curve.keyframe_points:
            kp.interpolation = "CONSTANT"
        curve.update()
    return copy


class VOLSKIN_AddonPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__
    cli_path: bpy.props.StringProperty(
        name="volskin CLI", subtype="FILE_PATH",
        description="The volskin program, used when Blender's Python cannot import the volskin module "
                    "(empty: found on PATH)")

    def draw(self, context):
        self.layout.prop(self, "cli_path")
        self.layout.label(text="Python module: " + ("found" if run_volskin.module() else "not found (the CLI is used)"))


class VOLSKIN_OT_bake(bpy.types.Operator):
    """Bake the active armature-deformed mesh's action with constant volume (a copy with shape keys)"""
    bl_idname = "object.volskin_bake"
    bl_label = "Bake constant volume"
    bl_options = {"REGISTER", "UNDO"}

    skinning: bpy.props.EnumProperty(name="Base skinning", default="lbs", items=[
        ("lbs", "Linear blend", "glTF's own skinning"), ("dqs", "Dual quaternion", ""),
        ("cor", "Centres of rotation", "Optimized centres of rotation (Le & Hodgins)")])
    correction: bpy.props.EnumProperty(name="Correction", default="smooth", items=[
        ("smooth", "Smooth", "Along the normals, smoothed (volskin's default)"), ("axis", "Axis", ""),
        ("normal", "Normal", ""), ("none", "None", "Plain skinning")])
    mu: bpy.props.FloatProperty(name="μ (smoothness)", default=10.0, min=0.0, soft_max=100.0,
                                description="Weight of the smoothness term of the smooth correction")
    keep_dir: bpy.props.StringProperty(name="Keep files in", default="", options={"HIDDEN"},
                                       description="Folder for the export and volskin's files (empty: a temporary one)")

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH" and _action_of(_armature_of(obj)) is not None

    def invoke(self, context, event):  # from the menu or the sidebar: the options first
        return context.window_manager.invoke_props_dialog(self)

    def draw(self, context):
        for name in ("skinning", "correction", "mu"):
            self.layout.prop(self, name)

    def execute(self, context):
        obj = context.active_object
        arm = _armature_of(obj)
        action = _action_of(arm)
        scene = context.scene
        fps = scene.render.fps / scene.render.fps_base
        wm = context.window_manager
        with tempfile.TemporaryDirectory(prefix="volskin_") as tmp:
            work = self.keep_dir or tmp
            os.makedirs(work, exist_ok=True)
            glb = os.path.join(work, "export.glb")
            wm.progress_begin(0, 100)
            try:
                export_glb(context, obj, arm, glb)
                options = {"skinning": self.skinning, "correction": self.correction, "mu": self.mu, "fps": fps}
                prefs = context.preferences.addons[__package__].preferences if __package__ in context.preferences.addons else None
                times, frames, rows, how = run_volskin.bake_frames(
                    glb, action.name, options, work, prefs.cli_path if prefs else "",
                    lambda done, total: wm.progress_update(int(100 * done / total)))
                # Blender's exporter writes frame f at time f / fps
                blender_frames = [int(round(t * fps)) for t in times]
                copy = add_shape_keys(context, obj, frames, blender_frames, vertex_map(obj, glb))
            except (run_volskin.VolskinError, ValueError, RuntimeError) as e:
                self.report({"ERROR"}, "volskin: " + str(e))
                return {"CANCELLED"}
            finally:
                wm.progress_end()
        drift = max((abs(r["corrected_drift"]) for r in rows if r["corrected_drift"] == r["corrected_drift"]), default=0)
        self.report({"INFO"}, f"volskin: {len(frames)} frames baked into '{copy.name}' with {how} "
                              f"(largest volume drift {drift:.1e})")
        return {"FINISHED"}


class VOLSKIN_PT_panel(bpy.types.Panel):
    bl_label = "volskin"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "volskin"

    def draw(self, context):
        self.layout.operator(VOLSKIN_OT_bake.bl_idname)


def _menu(self, context):
    self.layout.operator(VOLSKIN_OT_bake.bl_idname)


classes = (VOLSKIN_AddonPreferences, VOLSKIN_OT_bake, VOLSKIN_PT_panel)


def register():
    for c in classes:
        bpy.utils.register_class(c)
    bpy.types.VIEW3D_MT_object.append(_menu)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(_menu)
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
