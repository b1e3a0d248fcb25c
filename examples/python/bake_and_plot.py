#!/usr/bin/env python3
"""Bakes a character with volskin's Python module and plots its volume drift.

    PYTHONPATH=build/python python3 examples/python/bake_and_plot.py testdata/arm.glb drift.png

Streams the frames (one at a time: constant memory), compares plain linear
blend skinning with the corrected frames, and saves the plot (matplotlib's
Agg backend: no display needed).
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import volskin  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("character", help="rigged glTF 2.0 character (.gltf or .glb)")
    parser.add_argument("plot", help="PNG to write")
    parser.add_argument("--fps", type=float, default=30)
    parser.add_argument("--skinning", default="lbs", help="base skinning: lbs, dqs or cor")
    args = parser.parse_args()

    ch = volskin.load(args.character)
    baker = volskin.Baker(ch, skinning=args.skinning)
    times, skinned, corrected = [], [], []
    for f in baker.frames(fps=args.fps):
        times.append(f.time)
        skinned.append(100 * f.row["skinned_drift"])
        corrected.append(100 * f.row["corrected_drift"])

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(times, skinned, label=f"{args.skinning.upper()} (no correction)")
    ax.plot(times, corrected, label="volskin corrected")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("volume drift (%)")
    ax.set_title(f"{ch.source}: {len(ch.rest_volumes)} closed parts, {ch.vertex_count} vertices")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    worst = max(abs(c) for c in corrected) if corrected else float("nan")
    print(f"{len(times)} frames; largest drift {max(map(abs, skinned)):.4f} % skinned, {worst:.2e} % corrected; "
          f"plot in {args.plot}")


if __name__ == "__main__":
    main()
