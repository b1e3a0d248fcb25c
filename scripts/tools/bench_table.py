#!/usr/bin/env python3
"""The performance table of scripts/tools/bench.sh (issue 13), every ratio measured in one run.

Per-frame costs of volskin's CLI are differences of two bakes of the same file at two
frame rates (so loading, topology and precomputes cancel): (cost(hi) - cost(lo)) /
(frames(hi) - frames(lo)), the median over --repeats interleaved pairs. One-thread
figures use the child's CPU time (user + sys, robust to a shared machine); default-
thread figures use wall-clock time. Kernels (base skinnings, volumes, normals) come
from volskin_bench_frame, Blender's armature evaluation from scripts/tools/blender_eval.py.

    scripts/tools/bench_table.py BUILD_DIR [--quick] [--repeats N] [--json FILE]

--quick leaves out the 1M-vertex character, CGAL through the CLI and the memory run.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent


def run(cmd, env=None):
    """Runs cmd; returns (stdout text, cpu seconds, wall seconds, peak RSS in MiB)."""
    start = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env)
    out = p.stdout.read().decode(errors="replace")
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"bench_table: {' '.join(map(str, cmd))} failed:\n{out}")
    return out, ru.ru_utime + ru.ru_stime, wall, ru.ru_maxrss / 1024


class Bench:
    def __init__(self, build, repeats):
        self.build = Path(build)
        self.cli = self.build / "bin" / "volskin"
        self.out = self.build / "bench_out"
        self.repeats = repeats
        self.results = {}  # (character, metric) -> value

    def bake(self, path, fps, args, threads=1):
        shutil.rmtree(self.out, ignore_errors=True)
        cmd = [str(self.cli), "bake", str(path), "-o", str(self.out), "--fps", str(fps)] + args
        if threads:
            cmd += ["--threads", str(threads)]
        out, cpu, wall, rss = run(cmd)
        m = re.search(r"baked (\d+) frames", out)
        took = re.search(r"the exact check took ([0-9.]+) s", out)
        cgal = re.search(r"CGAL's check of \d+ frames ([0-9.]+) s", out)
        shutil.rmtree(self.out, ignore_errors=True)
        return {"frames": int(m.group(1)), "cpu": cpu, "wall": wall, "rss": rss,
                "exact_s": float(took.group(1)) if took else 0.0,
                "cgal_check_s": float(cgal.group(1)) if cgal else 0.0, "text": out}

    def per_frame(self, path, lo, hi, modes, threads=1, key="cpu"):
        """Per-frame seconds of each mode (name -> CLI args), interleaved, median of repeats.
        key "wall-check": wall clock less the CGAL check's (a fixed cost per bake, whose noise
        would swamp the difference on large meshes)."""
        diffs = {name: [] for name in modes}
        for _ in range(self.repeats):
            for name, args in modes.items():
                a, b = self.bake(path, lo, args, threads), self.bake(path, hi, args, threads)
                if key == "wall-check":
                    d = (b["wall"] - b["cgal_check_s"]) - (a["wall"] - a["cgal_check_s"])
                else:
                    d = b[key] - a[key]
                diffs[name].append(d / (b["frames"] - a["frames"]))
        return {name: statistics.median(v) for name, v in diffs.items()}


NONE = ["--format", "none", "--oracle", "off"]
LBS = ["--skinning", "lbs"]  # glTF's own skinning: the "plain" every ratio is against
COMPUTE = {
    "plain": NONE + LBS + ["--correction", "none"],
    "axis": NONE + LBS + ["--correction", "axis"],
    "normal": NONE + LBS + ["--correction", "normal"],
    "smooth": NONE + LBS + ["--correction", "smooth"],
    "cor": NONE + ["--skinning", "cor", "--correction", "none"],
    "default": NONE,  # LBS + smooth, per part
    "plain+exact": ["--format", "none", "--oracle", "fast"] + LBS + ["--correction", "none"],
    "default+exact": ["--format", "none", "--oracle", "fast"],
}
WRITERS = {
    "obj": ["--format", "obj", "--oracle", "off"] + LBS + ["--correction", "none"],
    "glb": ["--format", "glb", "--oracle", "off"] + LBS + ["--correction", "none"],
    "plain": NONE + LBS + ["--correction", "none"],
}
CGAL = {"cgal": ["--format", "none", "--oracle", "cgal"] + LBS + ["--correction", "none"],
        "plain": NONE + LBS + ["--correction", "none"]}
DEFAULT = {"default": []}  # obj, LBS + smooth per part, fast exact with the CGAL check: the defaults


def characters(build, quick):
    """(name, path, vertices hint, fps pairs for compute / writers / cgal) of every character."""
    data = build / "bench_data"
    data.mkdir(exist_ok=True)
    gen = build / "bin" / "volskin_make_character"
    chars = []
    sizes = [("gen_10k", 10000, (100, 2000), (10, 100), (1, 5)),
             ("gen_100k", 100000, (10, 300), (5, 30), (0.5, 2))]
    if not quick:
        sizes.append(("gen_1m", 1000000, (1, 30), (1, 10), None))
    for name, n, compute, writers, cgal in sizes:
        path = data / f"{name}.glb"
        if not path.exists():
            run([str(gen), str(path), str(n), "1", "2"])
        chars.append((name, path, compute, writers, cgal))
    for name, rel, compute, writers in [("elbow", "testdata/elbow.gltf", (1000, 10000), (100, 1000)),
                                        ("twist", "testdata/twist.glb", (1000, 10000), (100, 1000)),
                                        ("creature", "testdata/creature.gltf", (1000, 10000), (100, 1000))]:
        chars.append((name, ROOT / rel, compute, writers, (10, 60)))
    shared = ROOT.parent / "shared" / "assets"
    for name, rel, compute, writers in [("CesiumMan", "CesiumMan/glTF-Binary/CesiumMan.glb", (100, 3000), (30, 300)),
                                        ("Fox", "Fox/glTF-Binary/Fox.glb", (100, 3000), (30, 300))]:
        if (shared / rel).exists():
            chars.append((name, shared / rel, compute, writers, (5, 20)))
    return chars


def blender(path):
    """Blender's per-frame armature evaluation in ms, or None (not installed)."""
    exe = shutil.which("blender")
    if not exe:
        return None
    out, _, _, _ = run([exe, "-b", "-t", "1", "--factory-startup", "--python",
                        str(ROOT / "scripts" / "tools" / "blender_eval.py"), "--", str(path)])
    m = re.search(r"blender_eval: .* ([0-9.]+) ms/frame wall, ([0-9.]+) ms/frame cpu", out)
    return (float(m.group(1)), float(m.group(2))) if m else None


def kernels(build, path):
    """volskin_bench_frame's per-frame kernel times (ms, thread CPU min) and the vertex count."""
    out, _, _, _ = run([str(build / "bin" / "volskin_bench_frame"), "--rounds", "7", str(path)])
    k = {}
    for line in out.splitlines():
        f = line.split()
        if len(f) == 6 and f[0] == "bench_frame" and re.match(r"^[0-9.]+$", f[3]):
            k[f[2]] = float(f[3])
    return k, int(re.search(r"vertices (\d+)", out).group(1))


def frame_bytes(bench, path, fps_lo, fps_hi, args):
    """Bytes of output per frame (difference of two bakes), for MB/s."""
    sizes = []
    for fps in (fps_lo, fps_hi):
        shutil.rmtree(bench.out, ignore_errors=True)
        out, _, _, _ = run([str(bench.cli), "bake", str(path), "-o", str(bench.out), "--fps", str(fps), "--threads", "1"]
                           + args)
        frames = int(re.search(r"baked (\d+) frames", out).group(1))
        total = sum(f.stat().st_size for f in bench.out.iterdir() if f.suffix in (".obj", ".glb"))
        sizes.append((frames, total))
    shutil.rmtree(bench.out, ignore_errors=True)
    return (sizes[1][1] - sizes[0][1]) / (sizes[1][0] - sizes[0][0])


def measure_character(bench, name, path, compute, writers, cgal, quick):
    r = {}
    r["kernels"], r["vertices"] = kernels(bench.build, path)
    r.update(bench.per_frame(path, *compute, COMPUTE))
    r["plain_wall"] = bench.per_frame(path, *compute, {"plain": COMPUTE["plain"]}, key="wall")["plain"]
    w = bench.per_frame(path, *writers, WRITERS)
    r["obj"], r["glb"] = w["obj"] - w["plain"], w["glb"] - w["plain"]
    r["obj_bytes"] = frame_bytes(bench, path, *writers, WRITERS["obj"])
    r["glb_bytes"] = frame_bytes(bench, path, *writers, WRITERS["glb"])
    if cgal and not quick:
        c = bench.per_frame(path, *cgal, CGAL)
        r["cgal"] = c["cgal"] - c["plain"]
    r["default_wall"] = bench.per_frame(path, *writers, DEFAULT, threads=0, key="wall-check")["default"]
    r["blender"] = blender(path)
    print(f"bench_table: {name} done", file=sys.stderr, flush=True)
    return r


def memory_and_threads(bench, quick):
    """The 34k-vertex, 59-primitive character: peak RSS of 100 vs 1,000 frames, threads 1 vs 2."""
    path = bench.build / "bench_data" / "gen_34k_59.glb"
    if not path.exists():
        run([str(bench.build / "bin" / "volskin_make_character"), str(path), "34000", "59", "33.3"])
    r = {}
    if not quick:
        # Default bake (OBJ, LBS + smooth, fast exact + CGAL check): fps 3 -> 101 frames, fps 30 -> 1000.
        r["rss_100"] = bench.bake(path, 3, [], threads=0)
        r["rss_1000"] = bench.bake(path, 30, [], threads=0)
    ratios, walls = [], {1: [], 2: []}
    for i in range(max(5, bench.repeats)):
        # Alternating which goes first, so that a load change between them hits both ways.
        if i % 2:
            two, one = bench.bake(path, 6, [], threads=2), bench.bake(path, 6, [], threads=1)
        else:
            one, two = bench.bake(path, 6, [], threads=1), bench.bake(path, 6, [], threads=2)
        walls[1].append(one["wall"])
        walls[2].append(two["wall"])
        ratios.append(one["wall"] / two["wall"])
    r["threads"] = {"ratios": ratios, "wall_1": walls[1], "wall_2": walls[2], "frames": one["frames"]}
    return r


def fmt(x, digits=3):
    if x is None:
        return "-"
    return f"{x:.{digits}g}" if abs(x) < 1000 else f"{x:,.0f}"


def table(chars, res, mem):
    names = [c[0] for c in chars]
    lines = ["| per frame, ms (1 thread, CPU time, unless said) | " + " | ".join(names) + " |",
             "|---|" + "---|" * len(names)]

    def row(label, f, digits=3):
        cells = []
        for n in names:
            try:
                cells.append(fmt(f(res[n]), digits))
            except (KeyError, TypeError, ZeroDivisionError):
                cells.append("-")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")

    ms = 1e3
    row("vertices", lambda r: r["vertices"], 9)
    row("plain LBS + its volume", lambda r: ms * r["plain"])
    row("LBS + axis", lambda r: ms * r["axis"])
    row("LBS + normal", lambda r: ms * r["normal"])
    row("LBS + smooth", lambda r: ms * r["smooth"])
    row("CoR, no correction", lambda r: ms * r["cor"])
    row("default (LBS + smooth)", lambda r: ms * r["default"])
    row("default + fast exact volume", lambda r: ms * r["default+exact"])
    row("fast exact volume in the bake", lambda r: ms * (r["plain+exact"] - r["plain"]))
    row("CGAL volume in the bake (--oracle cgal)", lambda r: ms * r["cgal"])
    row("OBJ writer (normals, text, file)", lambda r: ms * r["obj"])
    row("OBJ writer, MB/s", lambda r: r["obj_bytes"] / r["obj"] / 1e6, 4)
    row("glb writer (normals, float32, file)", lambda r: ms * r["glb"])
    row("glb writer, MB/s", lambda r: r["glb_bytes"] / r["glb"] / 1e6, 4)
    row("default bake (OBJ + LBS + smooth + exact check), default threads, wall", lambda r: ms * r["default_wall"])
    row("plain LBS + its volume, wall", lambda r: ms * r["plain_wall"])
    row("kernel: LBS (skin_positions)", lambda r: r["kernels"]["lbs"])
    row("kernel: Skinner LBS", lambda r: r["kernels"]["skinner_lbs"])
    row("kernel: Skinner DQS", lambda r: r["kernels"]["skinner_dqs"])
    row("kernel: Skinner CoR", lambda r: r["kernels"]["skinner_cor"])
    row("kernel: float volume", lambda r: r["kernels"]["float_volume"])
    row("kernel: fast exact volume", lambda r: r["kernels"]["fast_exact_volume"])
    row("kernel: CGAL volume", lambda r: r["kernels"]["cgal_volume"])
    row("kernel: vertex normals", lambda r: r["kernels"]["normals"])
    row("Blender 3.4 armature evaluation, 1 thread (CPU)", lambda r: r["blender"][1])
    row("Blender 3.4 armature evaluation, 1 thread (wall)", lambda r: r["blender"][0])
    lines.append("| **ratios** | " + " | ".join("" for _ in names) + " |")
    row("default / plain (bar <= 3)", lambda r: r["default"] / r["plain"])
    row("(default + exact) / plain (bar <= 3.5)", lambda r: r["default+exact"] / r["plain"])
    row("axis / plain", lambda r: r["axis"] / r["plain"])
    row("smooth / plain", lambda r: r["smooth"] / r["plain"])
    row("fast exact / float volume, kernels (bar <= 3)",
        lambda r: r["kernels"]["fast_exact_volume"] / r["kernels"]["float_volume"])
    row("CGAL / fast exact, kernels", lambda r: r["kernels"]["cgal_volume"] / r["kernels"]["fast_exact_volume"])
    row("DQS / LBS (Skinner kernels)", lambda r: r["kernels"]["skinner_dqs"] / r["kernels"]["skinner_lbs"])
    row("CoR / LBS (Skinner kernels)", lambda r: r["kernels"]["skinner_cor"] / r["kernels"]["skinner_lbs"])
    row("Blender / plain (bar >= 40)", lambda r: r["blender"][1] / (ms * r["plain"]))
    row("Blender / plain, wall clock both", lambda r: r["blender"][0] / (ms * r["plain_wall"]))
    row("Blender / default correction (bar >= 10)", lambda r: r["blender"][1] / (ms * r["default"]))
    row("Blender / default bake at default threads (bar >= 2)", lambda r: r["blender"][1] / (ms * r["default_wall"]))
    if "gen_1m" in res and "gen_100k" in res:
        big, small = res["gen_1m"], res["gen_100k"]
        scale = lambda k: (big[k] / big["vertices"]) / (small[k] / small["vertices"])
        lines.append("")
        lines.append("| time per vertex, 1M / 100k (bar <= 1.3) | plain | default | default + exact | OBJ writer | default bake |")
        lines.append("|---|---|---|---|---|---|")
        lines.append("| | " + " | ".join(fmt(scale(k)) for k in ("plain", "default", "default+exact", "obj", "default_wall"))
                     + " |")
    lines.append("")
    lines.append("| 34k vertices, 59 primitives, default bake (OBJ) | value |")
    lines.append("|---|---|")
    if "rss_100" in mem:
        a, b = mem["rss_100"], mem["rss_1000"]
        lines.append(f"| peak RSS, {a['frames']} frames | {a['rss']:.0f} MiB |")
        lines.append(f"| peak RSS, {b['frames']} frames | {b['rss']:.0f} MiB |")
        lines.append(f"| ratio (bar <= 1.2) | {b['rss'] / a['rss']:.3f} |")
        lines.append(f"| wall, {b['frames']} frames, default threads | {b['wall']:.1f} s "
                     f"(exact check {b['exact_s']:.2f} s where reported) |")
    t = mem["threads"]
    lines.append(f"| threads 1 vs 2, {t['frames']} frames: wall 1 thread (median) | {statistics.median(t['wall_1']):.2f} s |")
    lines.append(f"| threads 1 vs 2: wall 2 threads (median) | {statistics.median(t['wall_2']):.2f} s |")
    lines.append(f"| speed-up, median of {len(t['ratios'])} interleaved pairs (bar >= 1.8) | "
                 f"{statistics.median(t['ratios']):.2f} (all: {', '.join(f'{x:.2f}' for x in t['ratios'])}) |")
    return "\n".join(lines)


def machine():
    model = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    return f"{os.cpu_count()} CPUs, {model}, load average {os.getloadavg()[0]:.1f} at the end"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json")
    a = ap.parse_args()
    bench = Bench(Path(a.build).resolve(), a.repeats)
    start = time.time()
    if not shutil.which("blender"):
        print("bench_table: blender is not installed (apt-get install blender): no Blender rows", file=sys.stderr)
    chars = characters(bench.build, a.quick)
    res = {name: measure_character(bench, name, path, c, w, g, a.quick) for name, path, c, w, g in chars}
    mem = memory_and_threads(bench, a.quick)
    print(table(chars, res, mem))
    print(f"\nmachine: {machine()}; {time.time() - start:.0f} s for the whole run")
    if a.json:
        for r in mem.values():
            if isinstance(r, dict):
                r.pop("text", None)
        Path(a.json).write_text(json.dumps({"results": res, "memory_threads": mem}, indent=1, default=str))


if __name__ == "__main__":
    main()
