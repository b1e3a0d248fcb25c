"""Runs volskin on an exported glb: the Python module where Blender's Python
imports it, else the volskin CLI (found on PATH or set in the preferences).
Yields (done, total) progress and returns the frames' positions (glTF space)."""
import csv
import os
import shutil
import subprocess

import numpy as np


def module():
    try:
        import volskin
        return volskin
    except ImportError:
        return None


class VolskinError(Exception):
    """A volskin error, its one-line message kept."""


def _read_obj(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                rows.append([float(x) for x in line.split()[1:4]])
    return np.array(rows, dtype=np.float64)


def bake_frames(glb, animation, options, work_dir, cli_path="", progress=None):
    """Frames of `animation` of `glb` corrected by volskin: (times, positions K x N x 3,
    report rows as dicts, how). `options`: Baker keywords (skinning, correction, mu, fps)."""
    vs = module()
    if vs is not None:
        try:
            ch = vs.load(glb)
            clip = animation if animation in [c["name"] for c in ch.clips] else None
            baker = vs.Baker(ch, animation=clip, **options)
            stream = baker.frames()
            times, frames, rows = [], [], []
            for f in stream:
                times.append(f.time)
                frames.append(f.positions.copy())
                rows.append(f.row)
                if progress:
                    progress(f.index + 1, len(stream))
            return times, np.stack(frames), rows, "the volskin Python module"
        except vs.Error as e:
            raise VolskinError(str(e)) from e
    return _bake_with_cli(glb, animation, options, work_dir, cli_path, progress)


def _cli(cli_path):
    exe = cli_path or shutil.which("volskin")
    if not exe or not os.path.exists(exe):
        raise VolskinError("neither the volskin Python module nor the volskin CLI was found: install one, "
                           "or set the CLI's path in the add-on's preferences")
    return exe


def _bake_with_cli(glb, animation, options, work_dir, cli_path, progress):
    exe = _cli(cli_path)
    out = os.path.join(work_dir, "frames")
    args = [exe, "bake", glb, "-o", out, "--format", "obj", "-q", "--force"]
    names = subprocess.run([exe, "info", glb, "--json"], capture_output=True, text=True)
    if animation and f'"{animation}"' in names.stdout:
        args += ["--animation", animation]
    for k, v in options.items():
        args += ["--" + k.replace("_", "-"), str(v)]
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != 0:
        raise VolskinError(r.stderr.strip().removeprefix("volskin: error: ") or f"volskin exited {r.returncode}")
    with open(os.path.join(out, "volume.csv")) as f:
        rows = [{k: (float(v) if v and k != "exact_method" else v) for k, v in row.items()} for row in csv.DictReader(f)]
    frames = []
    for i, row in enumerate(rows):
        frames.append(_read_obj(os.path.join(out, "frame_%04d.obj" % int(row["frame"]))))
        if progress:
            progress(i + 1, len(rows))
    return [row["time"] for row in rows], np.stack(frames), rows, exe
