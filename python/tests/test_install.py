# cmake --install puts the module under a prefix one names, importable from there.
import os
import subprocess
import sys

import pytest


def test_cmake_install_into_a_prefix(tmp_path):
    build = os.environ.get("VOLSKIN_BUILD_DIR")
    if not build:
        pytest.skip("VOLSKIN_BUILD_DIR is not set (ctest sets it)")
    subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path), "--component", "python"],
                   check=True, capture_output=True)
    site = tmp_path / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "dist-packages"
    assert list(site.glob("volskin*.so"))
    r = subprocess.run([sys.executable, "-c", "import volskin; print(volskin.__file__)"], capture_output=True,
                       text=True, env=dict(os.environ, PYTHONPATH=str(site)), cwd=str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(str(site))
