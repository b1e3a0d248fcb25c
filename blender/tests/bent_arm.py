"""A bent arm built in Blender: a closed tube along +X (two bones, the elbow at
x = 1 with weights blended over 0.8..1.2), and an action bending the elbow
0 -> 90 degrees over frames 1..25. Shared by the add-on's test and the render."""
import math

import bpy


def smoothstep(x, a, b):
    t = min(max((x - a) / (b - a), 0.0), 1.0)
    return t * t * (3 - 2 * t)


def build(rings=41, segments=24, radius=0.25, length=2.0, frames=25):
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o)
    verts, faces = [], []
    for k in range(rings):
        x = length * k / (rings - 1)
        for j in range(segments):
            phi = 2 * math.pi * j / segments
            verts.append((x, radius * math.cos(phi), radius * math.sin(phi)))
    for k in range(rings - 1):
        for j in range(segments):
            a, b = k * segments + j, k * segments + (j + 1) % segments
            faces.append((a, b, b + segments, a + segments))
    start, end = len(verts), len(verts) + 1
    verts += [(0.0, 0.0, 0.0), (length, 0.0, 0.0)]
    last = (rings - 1) * segments
    for j in range(segments):
        faces.append((start, (j + 1) % segments, j))
        faces.append((end, last + j, last + (j + 1) % segments))
    mesh = bpy.data.meshes.new("arm")
    mesh.from_pydata(verts, [], faces)
    mesh.update()
    arm_obj = bpy.data.objects.new("arm", mesh)
    bpy.context.scene.collection.objects.link(arm_obj)

    skel = bpy.data.armatures.new("skeleton")
    rig = bpy.data.objects.new("rig", skel)
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    upper = skel.edit_bones.new("upper")
    upper.head, upper.tail = (0, 0, 0), (1, 0, 0)
    lower = skel.edit_bones.new("lower")
    lower.head, lower.tail = (1, 0, 0), (2, 0, 0)
    lower.parent, lower.use_connect = upper, True
    bpy.ops.object.mode_set(mode="OBJECT")

    g_upper, g_lower = arm_obj.vertex_groups.new(name="upper"), arm_obj.vertex_groups.new(name="lower")
    for v in mesh.vertices:
        w = smoothstep(v.co.x, 0.8, 1.2)
        if w < 1:
            g_upper.add([v.index], 1 - w, "REPLACE")
        if w > 0:
            g_lower.add([v.index], w, "REPLACE")
    mod = arm_obj.modifiers.new("Armature", "ARMATURE")
    mod.object = rig

    scene = bpy.context.scene
    scene.render.fps, scene.render.fps_base = 24, 1.0
    scene.frame_start, scene.frame_end = 1, frames
    bone = rig.pose.bones["lower"]
    bone.rotation_mode = "QUATERNION"
    for f, angle in ((1, 0.0), (frames, math.radians(90))):
        bone.rotation_quaternion = (math.cos(angle / 2), 0, 0, math.sin(angle / 2))
        bone.keyframe_insert("rotation_quaternion", frame=f)
    rig.animation_data.action.name = "bend"
    for o in bpy.context.selected_objects:
        o.select_set(False)
    arm_obj.select_set(True)
    bpy.context.view_layer.objects.active = arm_obj
    return arm_obj, rig
