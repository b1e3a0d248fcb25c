# The module's numbers are the CLI's: positions, report rows, files byte for byte.
import math

import numpy as np
import pytest

import volskin
from conftest import ROOT, TESTDATA, read_obj_positions, read_report, same_files

ARM = TESTDATA / "arm.glb"


def same_number(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


def test_character_attributes():
    ch = volskin.load(str(ARM))
    assert ch.vertex_count == 1575 and ch.triangle_count == 2928
    assert ch.rest_positions.shape == (1575, 3) and ch.rest_positions.dtype == np.float64
    assert not ch.rest_positions.flags.writeable  # a view of the character, not a copy
    assert ch.triangles.shape == (2928, 3) and ch.triangles.dtype == np.uint32
    assert [c["name"] for c in ch.clips] == ["bend_elbow"]
    assert ch.skins[0]["joints"] == ["shoulder", "elbow", "wrist"]
    closed = [c for c in ch.components if c["closed"]]
    assert len(closed) == 1 and len(ch.rest_volumes) == 1
    assert abs(ch.rest_volumes[0] - 0.582343) < 1e-6  # testdata/README.md


@pytest.mark.parametrize("options, flags", [
    ({}, []),
    ({"skinning": "dqs", "mu": 3, "creases": "off"}, ["--skinning", "dqs", "--mu", "3", "--creases", "off"]),
    ({"correction": "axis", "fps": 12}, ["--correction", "axis", "--fps", "12"]),
])
def test_frames_equal_the_cli(cli, tmp_path, options, flags):
    cli("bake", ARM, "-o", tmp_path / "cli", "--format", "obj", "-q", *flags)
    rows = read_report(tmp_path / "cli" / "volume.csv")
    baker = volskin.Baker(volskin.load(str(ARM)), **options)
    frames = list(baker.frames())
    assert len(frames) == len(rows) > 10
    for f, r in zip(frames, rows):
        expected = np.array(read_obj_positions(tmp_path / "cli" / f"frame_{f.index:04d}.obj"))
        assert np.array_equal(f.positions, expected), f"frame {f.index}"
        assert f.normals.shape == f.positions.shape
        for k, v in f.row.items():
            if k == "exact_method":  # CGAL re-checks some frames of a bake: "fast+cgal" there
                assert r[k] in (v, "fast+cgal"), (f.index, k)
            else:
                assert same_number(v, r[k]), (f.index, k, v, r[k])
    # frame(t) is the same frame as the stream's
    last = baker.frame(frames[-1].time)
    assert np.array_equal(last.positions, frames[-1].positions)
    assert last.row["corrected_drift"] == frames[-1].row["corrected_drift"]


@pytest.mark.parametrize("fmt", ["rig", "obj", "glb"])
def test_bake_writes_what_the_cli_writes(cli, tmp_path, fmt):
    cli("bake", ARM, "-o", tmp_path / "cli", "--format", fmt, "--mu", "4", "-q")
    baker = volskin.Baker(volskin.load(str(ARM)), mu=4)
    seen = []
    summary = baker.bake(str(tmp_path / "py"), format=fmt, progress=lambda done, total: seen.append((done, total)))
    names = same_files(tmp_path / "cli", tmp_path / "py")
    assert "volume.csv" in [str(n) for n in names]
    assert summary["frames"] == 31 and len(summary["rows"]) == 31
    assert seen and seen[-1] == (31, 31)
    assert summary["max_abs_drift"] < (1e-7 if fmt == "glb" else 1e-9)  # glb: float32
    d = volskin.diff(str(tmp_path / "cli"), str(tmp_path / "py"))
    assert d["within_tolerance"] and d["positions_compared"] and not d["differences"]


def test_diff_finds_a_difference(tmp_path):
    ch = volskin.load(str(ARM))
    volskin.Baker(ch).bake(str(tmp_path / "a"))
    volskin.Baker(ch, skinning="dqs").bake(str(tmp_path / "b"))
    d = volskin.diff(str(tmp_path / "a"), str(tmp_path / "b"))
    assert not d["within_tolerance"] and d["differences"]
    assert max(f["max_distance"] for f in d["frames"]) > 1e-6


SHARED = ROOT.parent / "shared" / "assets"  # the shared Khronos characters (../shared/assets/README.md)


@pytest.mark.parametrize("name, fmt", [("CesiumMan", "rig"), ("Fox", "glb")])
def test_real_characters_bake_as_the_cli(cli, tmp_path, name, fmt):
    path = SHARED / name / "glTF-Binary" / f"{name}.glb"
    if not path.exists():
        pytest.skip(f"{path} is absent (the shared Khronos characters, ../shared/assets)")
    cli("bake", path, "-o", tmp_path / "cli", "--format", fmt, "--fps", "10", "-q")
    volskin.Baker(volskin.load(str(path)), fps=10).bake(str(tmp_path / "py"), format=fmt)
    same_files(tmp_path / "cli", tmp_path / "py")


@pytest.mark.parametrize("fmt, flags", [("text", []), ("summary", ["--summary"]), ("json", ["--json"])])
def test_info_is_the_cli_info(cli, fmt, flags):
    assert volskin.load(str(ARM)).info(format=fmt).strip() == cli("info", str(ARM), *flags).stdout.strip()
