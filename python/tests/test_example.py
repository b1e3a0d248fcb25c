# examples/python/bake_and_plot.py runs headless and writes its plot.
import os
import subprocess
import sys

import pytest

from conftest import ROOT, TESTDATA


def test_bake_and_plot_runs_headless(tmp_path):
    pytest.importorskip("matplotlib", reason="python3-matplotlib is not installed")
    png = tmp_path / "drift.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "bake_and_plot.py"),
                        str(TESTDATA / "arm.glb"), str(png)], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert "31 frames" in r.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000
