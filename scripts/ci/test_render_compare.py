#!/usr/bin/env python3
"""Smoke and geometry tests for scripts/tools/render_compare.py (unittest).

Run: python3 scripts/ci/test_render_compare.py (or scripts/ci/test_render_compare.sh,
which skips when matplotlib is missing). Writes only to a temporary folder.
"""

import math
import os
import struct
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
import render_compare as rc  # noqa: E402

# Unit cube [0,1]^3 as glTF meshes store it: 4 vertices per face (24 in all,
# positions duplicated at the edges), counter-clockwise seen from outside.
CUBE_FACES = [
    ((0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)),  # z = 0, normal -z
    ((0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)),  # z = 1, normal +z
    ((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)),  # y = 0, normal -y
    ((0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)),  # y = 1, normal +y
    ((0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)),  # x = 0, normal -x
    ((1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)),  # x = 1, normal +x
]


def cube(scale=(1.0, 1.0, 1.0)):
    V = np.array([p for face in CUBE_FACES for p in face], dtype=float) * np.array(scale)
    F = np.array([(4 * f, 4 * f + 1, 4 * f + 2) for f in range(6)] + [(4 * f, 4 * f + 2, 4 * f + 3) for f in range(6)])
    return V, F


def write_obj(path, V, F):
    with open(path, "w") as fh:
        fh.write("# test\n")
        for v in V:
            fh.write("v %r %r %r\n" % tuple(float(c) for c in v))
        for t in F:
            fh.write("f %d %d %d\n" % tuple(int(i) + 1 for i in t))


class SectionTest(unittest.TestCase):
    def test_cube_cut_parallel_to_a_face_is_the_unit_square(self):
        V, F = cube()
        loops, area = rc.section(V, F, (0.3, 0.6, 0.5), (0, 0, 1))
        self.assertEqual(len(loops), 1)
        self.assertTrue(loops[0].closed)
        self.assertAlmostEqual(loops[0].perimeter(), 4.0, places=12)
        self.assertAlmostEqual(area, 1.0, places=12)  # outward faces: positive
        np.testing.assert_allclose(loops[0].points[:, 2], 0.5)

    def test_reversed_faces_give_negative_area(self):
        V, F = cube()
        _, area = rc.section(V, F[:, ::-1], (0.5, 0.5, 0.5), (0, 0, 1))
        self.assertAlmostEqual(area, -1.0, places=12)

    def test_diagonal_cut_through_the_centre_is_a_regular_hexagon(self):
        V, F = cube()
        loops, area = rc.section(V, F, (0.5, 0.5, 0.5), (1, 1, 1))
        self.assertEqual(len(loops), 1)
        self.assertTrue(loops[0].closed)
        # 12 segments (the plane crosses both triangles of each face), first point repeated.
        self.assertEqual(len(loops[0].points), 13)
        np.testing.assert_allclose(loops[0].points.sum(axis=1), 1.5)
        self.assertAlmostEqual(loops[0].perimeter(), 3 * math.sqrt(2), places=12)
        self.assertAlmostEqual(area, 3 * math.sqrt(3) / 4, places=12)

    def test_cut_through_vertices_is_the_corner_triangle(self):
        # x + y + z = 1 passes exactly through three cube corners.
        V, F = cube()
        loops, area = rc.section(V, F, (1, 0, 0), (1, 1, 1))
        closed = [lp for lp in loops if lp.closed]
        self.assertEqual(len(closed), 1)
        self.assertAlmostEqual(closed[0].perimeter(), 3 * math.sqrt(2), places=12)
        self.assertAlmostEqual(area, math.sqrt(3) / 2, places=12)

    def test_plane_missing_the_mesh_gives_nothing(self):
        V, F = cube()
        self.assertEqual(rc.section(V, F, (0, 0, 2), (0, 0, 1)), ([], 0.0))

    def test_carry_finds_the_same_material_points_in_another_pose(self):
        V, F = cube()
        loops, _ = rc.section(V, F, (0.5, 0.5, 0.25), (0, 0, 1))
        moved = V * 2.0 + 1.0
        np.testing.assert_allclose(loops[0].carry(moved), loops[0].points * 2.0 + 1.0, atol=1e-12)

    def test_thinnest_cut_of_a_long_box_is_across_it(self):
        V, F = cube((4.0, 1.0, 1.0))
        normal, loop = rc.thinnest_cut(V, F, np.array([2.0, 0.5, 0.5]), rc.weld(V))
        self.assertGreater(abs(normal[0]), 0.999)
        self.assertAlmostEqual(loop.perimeter(), 4.0, places=3)

    def test_point_outside_has_no_thinnest_cut(self):
        V, F = cube()
        self.assertEqual(rc.thinnest_cut(V, F, np.array([3.0, 3.0, 3.0]), rc.weld(V)), (None, None))

    def test_kabsch_recovers_a_rigid_motion(self):
        rng = np.random.default_rng(1)
        A = rng.standard_normal((20, 3))
        c, s = math.cos(0.7), math.sin(0.7)
        R = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
        R2, t2, rms = rc.kabsch(A, A @ R.T + [1.0, 2.0, 3.0])
        np.testing.assert_allclose(R2, R, atol=1e-12)
        np.testing.assert_allclose(t2, [1.0, 2.0, 3.0], atol=1e-12)
        self.assertLess(rms, 1e-12)


class ScaleTest(unittest.TestCase):
    def test_nice_steps_are_round_and_near_the_asked_count(self):
        for vmax in (0.0475, 0.122, 1.0, 0.3, 7e-4, 3.3e-9, 187.0):
            step = rc.nice_step(vmax, 12)
            mantissa = step / 10.0 ** math.floor(math.log10(step) + 1e-9)
            self.assertTrue(any(abs(mantissa - m) < 1e-9 for m in (1.0, 2.0, 2.5, 5.0)), (vmax, step))
            self.assertTrue(8 <= math.ceil(vmax / step - 1e-9) <= 16, (vmax, step))


class ReadTest(unittest.TestCase):
    def test_polygons_slashes_and_negative_indices(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "quad.obj")
            with open(path, "w") as fh:
                fh.write("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 4/1\nf -4 -2 -1\n")
            V, F = rc.read_obj(path)
            self.assertEqual(V.shape, (4, 3))
            np.testing.assert_array_equal(F, [[0, 1, 2], [0, 2, 3], [0, 2, 3]])

    def test_bad_files_raise_input_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "bad.obj")
            for text in ("v 0 0\nf 1 1 1\n", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "v 0 0 x\n", ""):
                with open(path, "w") as fh:
                    fh.write(text)
                with self.assertRaises(rc.InputError):
                    rc.read_obj(path)
            with self.assertRaises(rc.InputError):
                rc.read_obj(os.path.join(tmp, "missing.obj"))

    def test_csv_empty_fields_are_nan(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "volume.csv")
            with open(path, "w") as fh:
                fh.write("frame,time,skinned_drift,corrected_drift\n0,0,0.5,\n1,0.5,,0.25\n")
            rep = rc.read_csv(path)
            np.testing.assert_array_equal(rep["frame"], [0, 1])
            self.assertTrue(math.isnan(rep["corrected_drift"][0]))
            self.assertTrue(math.isnan(rep["skinned_drift"][1]))


def png_size(path):
    with open(path, "rb") as fh:
        head = fh.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    return struct.unpack(">II", head[16:24])


class PictureTest(unittest.TestCase):
    """End to end: two tiny bake folders written here, then both commands."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        d = self.tmp.name
        V, F = cube((3.0, 1.0, 1.0))
        bent = V.copy()
        bent[:, 1] += 0.2 * np.sin(V[:, 0])  # frame 1 of the "plain" bake
        fixed = bent.copy()
        fixed[V[:, 0] > 2.5, 2] += 0.3  # the "corrected" bake moves one end
        csv_head = ("frame,time,rest_volume,target_volume,skinned_volume,corrected_volume,skinned_drift,"
                    "corrected_drift,exact_volume,exact_drift,max_displacement,rms_displacement\n")
        for name, frame1, drift in (("plain", bent, "-0.01"), ("fixed", fixed, "1e-16")):
            os.makedirs(os.path.join(d, name))
            write_obj(os.path.join(d, name, "frame_0000.obj"), V, F)
            write_obj(os.path.join(d, name, "frame_0001.obj"), frame1, F)
            with open(os.path.join(d, name, "volume.csv"), "w") as fh:
                fh.write(csv_head + "0,0,3,3,3,3,0,0,3,0,0,0\n")
                fh.write(f"1,0.5,3,3,2.97,3,-0.01,{drift},3,,0.3,0.1\n")
        self.dirs = {n: os.path.join(d, n) for n in ("plain", "fixed")}

    def tearDown(self):
        self.tmp.cleanup()

    def test_frames_picture(self):
        out = os.path.join(self.tmp.name, "img", "frames.png")
        rc_code = rc.main(["frames", "--out", out, "--size", "600x250", "--title", "t",
                           "--section-plane", "1.5,0.5,0.5,1,0,0", "--section-plane", "auto",
                           f"plain={self.dirs['plain']}", f"fixed={self.dirs['fixed']}"])
        self.assertEqual(rc_code, 0)
        self.assertGreater(os.path.getsize(out), 1000)
        self.assertEqual(png_size(out), (600, 250))

    def test_frames_picture_by_time_without_quantizing(self):
        out = os.path.join(self.tmp.name, "frames_t.png")
        self.assertEqual(rc.main(["frames", "--out", out, "--time", "0.4", "--no-quantize", "--no-section",
                                  f"plain={self.dirs['plain']}", f"fixed={self.dirs['fixed']}"]), 0)
        self.assertGreater(os.path.getsize(out), 1000)

    def test_drift_picture(self):
        out = os.path.join(self.tmp.name, "drift.png")
        self.assertEqual(rc.main(["drift", "--out", out, "--size", "500x200", f"plain={self.dirs['plain']}",
                                  f"fixed={os.path.join(self.dirs['fixed'], 'volume.csv')}"]), 0)
        self.assertEqual(png_size(out), (500, 200))

    def test_an_uncorrected_bake_is_not_called_corrected(self):
        # The demo's plain LBS bake (--correction none): corrected drift = skinned, nothing moved.
        plain = {"skinned_drift": np.array([0, -0.02]), "corrected_drift": np.array([0, -0.02]),
                 "max_displacement": np.array([0.0, 0.0])}
        fixed = {"skinned_drift": np.array([0, -0.02]), "corrected_drift": np.array([0, 1e-16]),
                 "max_displacement": np.array([0.0, 0.01])}
        self.assertEqual(rc.drift_label("plain LBS", plain), "plain LBS (uncorrected)")
        self.assertEqual(rc.drift_label("volskin", fixed), "volskin: corrected")

    def test_different_meshes_are_refused(self):
        other = os.path.join(self.tmp.name, "other")
        os.makedirs(other)
        V, F = cube()
        write_obj(os.path.join(other, "frame_0001.obj"), V[:20], F[:4])
        out = os.path.join(self.tmp.name, "x.png")
        self.assertEqual(rc.main(["frames", "--out", out, f"a={self.dirs['plain']}", f"b={other}"]), 2)
        self.assertFalse(os.path.exists(out))

    def test_missing_frame_is_refused(self):
        out = os.path.join(self.tmp.name, "x.png")
        self.assertEqual(rc.main(["frames", "--out", out, "--frame", "7", self.dirs["plain"]]), 2)


if __name__ == "__main__":
    unittest.main()
