"""Headless test of the Blender add-on (Debian's Blender 3.4):

    VOLSKIN_CLI=build/bin/volskin PYTHONPATH=build/python \
      blender -b --factory-startup --python-exit-code 1 --python blender/tests/test_addon.py

A bent arm built here (mesh + armature + action) is baked through the add-on's
operator; the copy it makes plays with a volume drift <= 1e-6 at every frame,
measured from Blender's evaluated mesh, equals a CLI bake of the same export
within float32, and the original is untouched. Then the same with the CLI
instead of the Python module (the add-on's fallback)."""
import os
import pathlib
import subprocess
import sys
import tempfile

import bpy
import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]
import bent_arm  # noqa: E402
import volskin_addon  # noqa: E402
from volskin_addon import run_volskin  # noqa: E402

CLI = os.environ.get("VOLSKIN_CLI", "")


def coords(mesh):
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(np.float64)


def volume(mesh, co):
    mesh.calc_loop_triangles()
    tri = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int64)
    mesh.loop_triangles.foreach_get("vertices", tri)
    p = co[tri.reshape(-1, 3)]
    return np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6


def evaluated(obj, frame):
    bpy.context.scene.frame_set(frame)
    ev = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = ev.to_mesh()
    co = coords(mesh)
    v = volume(mesh, co)
    ev.to_mesh_clear()
    return co, v


def cli_frames(glb, out):
    subprocess.run([CLI, "bake", glb, "-o", out, "--format", "obj", "--fps", "24", "-q"], check=True)
    frames = []
    for k in range(25):
        rows = [line.split()[1:4] for line in open(os.path.join(out, "frame_%04d.obj" % k)) if line.startswith("v ")]
        frames.append(np.array(rows, dtype=np.float64))
    return frames


def bake_and_check(tmp, label):
    arm, rig = bent_arm.build()
    rest = coords(arm.data)
    rest_volume = volume(arm.data, rest)
    assert bpy.ops.object.volskin_bake(skinning="lbs", correction="smooth", mu=10.0, keep_dir=tmp) == {"FINISHED"}
    copy = bpy.data.objects["arm_volskin"]
    assert arm.data.shape_keys is None and np.array_equal(coords(arm.data), rest), "the original was changed"
    assert [m.type for m in arm.modifiers] == ["ARMATURE"] and not [m for m in copy.modifiers if m.type == "ARMATURE"]
    assert len(copy.data.shape_keys.key_blocks) == 26  # Basis + 25 frames
    lbs_drift = max(abs(evaluated(arm, f)[1] / rest_volume - 1) for f in range(1, 26))
    assert lbs_drift > 1e-2, lbs_drift  # the bend loses volume without volskin
    vmap = volskin_addon.vertex_map(arm, os.path.join(tmp, "export.glb"))
    reference = cli_frames(os.path.join(tmp, "export.glb"), os.path.join(tmp, "cli")) if CLI else None
    worst_drift = worst_distance = 0.0
    for f in range(1, 26):
        co, v = evaluated(copy, f)
        worst_drift = max(worst_drift, abs(v / rest_volume - 1))
        if reference is not None:
            p = reference[f - 1][vmap]
            worst_distance = max(worst_distance, np.abs(co - np.stack([p[:, 0], -p[:, 2], p[:, 1]], axis=1)).max())
    print(f"{label}: plain LBS drift up to {lbs_drift:.3e}; baked copy's drift (Blender's evaluated mesh) up to "
          f"{worst_drift:.3e}; largest distance to the CLI's frames {worst_distance:.3e}")
    assert worst_drift <= 1e-6, worst_drift
    assert reference is None or worst_distance <= 2 * 2.0 * 2 ** -24 * 4, worst_distance  # float32 at |x| <= 2
    return worst_drift


def main():
    if not hasattr(np, "bool"):
        np.bool = bool
    volskin_addon.register()
    if run_volskin.module() is None:
        print("note: the volskin Python module is not importable here (PYTHONPATH=build/python): CLI only")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = os.environ.get("VOLSKIN_BLENDER_KEEP", tmp)
        bake_and_check(os.path.join(tmp, "module"), "with " + ("the module" if run_volskin.module() else "the CLI"))
        if CLI and run_volskin.module() is not None:
            os.environ["PATH"] = os.path.dirname(CLI) + os.pathsep + os.environ["PATH"]
            sys.modules["volskin"] = None  # the add-on's fallback: the CLI on PATH
            bake_and_check(os.path.join(tmp, "cli_path"), "with the CLI")
        # errors come back as Blender reports (bpy.ops turns an ERROR report into RuntimeError)
        sys.modules["volskin"] = None
        os.environ["PATH"] = "/nonexistent"
        bent_arm.build()
        try:
            bpy.ops.object.volskin_bake()
            raise AssertionError("no error reported without volskin")
        except RuntimeError as e:
            assert "neither the volskin Python module nor the volskin CLI was found" in str(e), e
        assert "arm_volskin" not in bpy.data.objects
        bpy.data.objects["rig"].animation_data.action = None
        assert not volskin_addon.VOLSKIN_OT_bake.poll(bpy.context)
    print("blender add-on test: OK")


main()
