# Errors are Python exceptions with the library's one-line messages.
import pytest

import volskin
from conftest import TESTDATA


@pytest.mark.parametrize("name, field", [
    ("nan_position.gltf", "attributes.POSITION"), ("joint_range.gltf", "attributes.JOINTS_0"), ("truncated.glb", "GLB header"),
    ("singular_ibm.gltf", "skins[0].inverseBindMatrices[0]"),
])
def test_bad_file_raises_input_error_with_file_and_field(cli, name, field):
    path = str(TESTDATA / "bad" / name)
    with pytest.raises(volskin.InputError) as e:
        volskin.load(path)
    assert isinstance(e.value, volskin.Error)
    assert e.value.file == path and field in e.value.field
    assert str(e.value).startswith(path + ": ")
    r = cli("info", path, check=False)
    assert r.returncode == 2
    assert r.stderr.strip() == "volskin: error: " + str(e.value)  # the CLI's message


def test_missing_file():
    with pytest.raises(volskin.InputError, match="nothing_here.glb"):
        volskin.load("nothing_here.glb")


@pytest.mark.parametrize("kw, flag", [
    ({"mu": -1}, "--mu"), ({"fps": 0}, "--fps"), ({"max_change": 0}, "--max-change"),
    ({"normal_smoothing": 5000}, "--normal-smoothing"), ({"p": -1}, "--p/--q"),
])
def test_bad_option_raises_option_error_with_the_library_message(cli, kw, flag):
    ch = volskin.load(str(TESTDATA / "arm.glb"))
    with pytest.raises(volskin.OptionError) as e:
        volskin.Baker(ch, **kw)
    name = next(iter(kw))
    assert e.value.option in (name, "p/q")
    r = cli("bake", TESTDATA / "arm.glb", "-o", "unused", flag.split("/")[0], str(kw[name]), check=False)
    assert r.returncode == 2
    assert r.stderr.strip() == f"volskin: error: {flag}: {e.value.problem}"


def test_bad_choice_and_unknown_keyword():
    ch = volskin.load(str(TESTDATA / "arm.glb"))
    with pytest.raises(volskin.OptionError, match="correction: 'fancy' is not one of smooth, axis, normal, none"):
        volskin.Baker(ch, correction="fancy")
    with pytest.raises(TypeError, match="unexpected keyword argument 'correctoin'"):
        volskin.Baker(ch, correctoin="axis")
    with pytest.raises(volskin.InputError, match="no_such_clip"):
        volskin.Baker(ch, animation="no_such_clip")
    with pytest.raises(volskin.OptionError, match="format: 'fbx' is not one of"):
        volskin.Baker(ch).bake("unused", format="fbx")


def test_output_error(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(volskin.OutputError):
        volskin.Baker(volskin.load(str(TESTDATA / "arm.glb"))).bake(str(tmp_path / "file" / "out"))


def test_numbers_from_numpy_and_wrong_types():
    import numpy as np
    ch = volskin.load(str(TESTDATA / "arm.glb"))
    a = volskin.Baker(ch, threads=np.int64(2), mu=np.float64(3)).frame(1.0)
    b = volskin.Baker(ch, threads=2, mu=3.0).frame(1.0)
    assert (a.positions == b.positions).all()
    with pytest.raises(volskin.OptionError, match="threads: must be a whole number"):
        volskin.Baker(ch, threads=1.5)
    with pytest.raises(volskin.OptionError, match="fps: must be a number, not str"):
        volskin.Baker(ch, fps="30")
