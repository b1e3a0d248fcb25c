#!/usr/bin/env python3
"""Pictures of volskin bakes: shaded frames side by side, cross-sections, drift plots.

Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib); runs
headless (Agg). Bakes are folders written by `volskin bake ... -o DIR` (OBJ
frames frame_NNNN.obj and volume.csv); all bakes of one input have the same
vertex order and triangles, which is what makes per-vertex comparison possible.

  render_compare.py frames --out PNG [--frame K | --time T] [--title T]
        [--reference DIR|LABEL] [--view=ELEV,AZIM] [--section-plane PLANE]...
        [--no-section] [--rest DIR | --rest-obj FILE | --no-rest] LABEL=DIR ...
      One shaded panel per bake at frame K (default: the last frame), same
      orthographic camera and limits, coloured by |u| = |p - p_ref| per vertex
      (p_ref: the same vertex in the --reference bake, default the first
      panel, which is drawn grey), one shared stepped colour scale. Then one
      panel per section plane with the section curves of every bake overlaid
      (reference dashed, rest pose dotted grey, folded-over loops
      dash-dotted) and each section's signed area. PLANE is
      PX,PY,PZ,NX,NY,NZ, or PX,PY,PZ (the thinnest cut through that point),
      or across / profile / auto: found from where the reference deforms most
      against the rest pose (auto_planes). The rest pose is --rest DIR's
      frame_0000.obj, --rest-obj, or by default the reference bake's frame 0.
      DIR may also be a single .obj file.

  render_compare.py drift --out PNG [--x time|frame] [--no-log] LABEL=CSV ...
      Volume drift per frame from volume.csv files (or bake folders):
      skinned_drift dashed, corrected_drift solid (percent), one colour per
      label; a second panel shows |corrected_drift| on a log scale (and
      |exact_drift|, the exact volume CGAL checks, as crosses). Empty fields are gaps.

Coordinates are the OBJ's (glTF world space, Y up). The camera is given as
elevation above the XZ plane and azimuth about +Y, in degrees; azimuth 0 and
elevation 0 look along -Z (X to the right, Y up).

Exit codes: 0 success, 2 bad input or usage, 1 numpy or matplotlib missing.
"""

import argparse
import csv
import io
import math
import os
import re
import sys

try:
    import numpy as np

    import matplotlib
except ImportError as e:
    sys.exit(f"render_compare: needs numpy and matplotlib ({e}; this is {sys.executable}). "
             "Debian: apt-get install python3-numpy python3-matplotlib, then run it with /usr/bin/python3")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.colors import BoundaryNorm, LinearSegmentedColormap, Normalize  # noqa: E402


class InputError(Exception):
    """Bad input: a message naming the file and the problem."""


# ---------------------------------------------------------------------------
# Reading


def read_obj(path):
    """Reads an OBJ: returns (V, F): V (n, 3) float64 positions, F (m, 3) int
    zero-based triangles (polygons are fan-triangulated; negative indices are
    relative, as in the OBJ spec). Raises InputError on a malformed file."""
    try:
        with open(path, "r", encoding="utf-8", errors="replace") as fh:
            lines = fh.read().splitlines()
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}") from None
    vlines = [ln[2:] for ln in lines if ln.startswith("v ")]
    flines = [ln[2:] for ln in lines if ln.startswith("f ")]
    try:
        V = np.array(" ".join(vlines).split(), dtype=np.float64)
        if len(V) != 3 * len(vlines):
            raise InputError(f"{path}: a vertex line does not have exactly 3 coordinates")
        V = V.reshape(-1, 3)
        # Only the position index of v/vt/vn counts.
        tokens = [[t.split("/", 1)[0] for t in ln.split()] for ln in flines]
        if all(len(t) == 3 for t in tokens):
            F = np.array(tokens, dtype=np.int64).reshape(-1, 3)
        else:
            tris = []
            for t in tokens:
                if len(t) < 3:
                    raise InputError(f"{path}: a face has fewer than 3 vertices")
                tris += [(t[0], t[k], t[k + 1]) for k in range(1, len(t) - 1)]
            F = np.array(tris, dtype=np.int64).reshape(-1, 3)
    except ValueError as e:
        raise InputError(f"{path}: malformed number: {e}") from None
    F = np.where(F > 0, F - 1, len(V) + F)  # vertices before any face: relative indices resolve simply
    if len(V) == 0 or len(F) == 0:
        raise InputError(f"{path}: no vertices or no faces")
    if F.min() < 0 or F.max() >= len(V):
        raise InputError(f"{path}: face index out of range ({len(V)} vertices)")
    return V, F


TEXT_COLUMNS = {"exact_method"}  # volume.csv's non-numeric columns, not read


def read_csv(path):
    """Reads a volume.csv: returns {column: float array}, empty fields as NaN."""
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}") from None
    if not rows:
        raise InputError(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    cols = {h: [] for h in header if h not in TEXT_COLUMNS}
    for lineno, row in enumerate(rows[1:], 2):
        if not any(c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise InputError(f"{path}:{lineno}: {len(row)} fields, header has {len(header)}")
        for h, c in zip(header, row):
            c = c.strip()
            if h in TEXT_COLUMNS:
                continue
            try:
                cols[h].append(float(c) if c else math.nan)
            except ValueError:
                raise InputError(f"{path}:{lineno}: {h}: not a number: {c!r}") from None
    return {h: np.asarray(v, dtype=np.float64) for h, v in cols.items()}


def frame_files(folder):
    """Sorted [(frame number, path)] of the frame_NNNN.obj files in folder."""
    try:
        names = os.listdir(folder)
    except OSError as e:
        raise InputError(f"{folder}: cannot list: {e.strerror}") from None
    found = []
    for n in names:
        m = re.fullmatch(r"frame_(\d+)\.obj", n)
        if m:
            found.append((int(m.group(1)), os.path.join(folder, n)))
    if not found:
        raise InputError(f"{folder}: no frame_NNNN.obj files (bake with --format obj)")
    return sorted(found)


def resolve_frame(folder, frame, time):
    """The OBJ path of one frame of a bake folder: frame number (negative counts
    from the end, -1 = last), or the frame whose volume.csv time is nearest."""
    files = frame_files(folder)
    if time is not None:
        rep = read_csv(os.path.join(folder, "volume.csv"))
        if "time" not in rep or "frame" not in rep or len(rep["time"]) == 0:
            raise InputError(f"{folder}/volume.csv: needs frame and time columns")
        frame = int(rep["frame"][int(np.nanargmin(np.abs(rep["time"] - time)))])
    numbers = [n for n, _ in files]
    if frame < 0:
        if -frame > len(files):
            raise InputError(f"{folder}: frame {frame}: only {len(files)} frames")
        return files[frame]
    if frame not in numbers:
        raise InputError(f"{folder}: no frame_{frame:04d}.obj (frames {numbers[0]}..{numbers[-1]})")
    return files[numbers.index(frame)]


def parse_pair(text):
    """LABEL=PATH -> (label, path); a bare PATH is labelled by its name."""
    if "=" in text:
        label, path = text.split("=", 1)
        if label:
            return label, path
        text = path
    return os.path.basename(os.path.normpath(text)), text


def parse_floats(text, counts, what):
    try:
        vals = [float(t) for t in text.split(",")]
    except ValueError:
        raise InputError(f"{what}: not a comma-separated list of numbers: {text!r}") from None
    if len(vals) not in counts:
        raise InputError(f"{what}: expected {' or '.join(map(str, counts))} numbers, got {len(vals)}")
    return vals


# ---------------------------------------------------------------------------
# Geometry


def weld(V, rel_tol=1e-9):
    """Ids of welded positions: vertices that round to the same point of a
    grid of rel_tol times the bounding box's longest side share an id. Seams and caps in glTF meshes
    duplicate positions; sections chain across them through these ids."""
    scale = max(float(np.ptp(V, axis=0).max()), 1e-300) * rel_tol
    keys = np.round(V / scale).astype(np.int64)
    _, ids = np.unique(keys, axis=0, return_inverse=True)
    return ids.reshape(-1)


class Loop:
    """One piece of a plane section: points (k, 3), closed, signed area, and
    for every point the mesh edge (lo, hi vertex indices) and parameter t it
    lies at, p = V[lo] + t (V[hi] - V[lo]), so the same material curve can be
    found in another pose of the mesh (carry)."""

    def __init__(self, points, closed, area, lo, hi, t):
        self.points, self.closed, self.area, self.lo, self.hi, self.t = points, closed, area, lo, hi, t

    def carry(self, V):
        """The same material points on a mesh with the same vertex order."""
        return V[self.lo] + self.t[:, None] * (V[self.hi] - V[self.lo])

    def perimeter(self):
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())


def section(V, F, point, normal, ids=None):
    """Intersection of a triangle mesh with the plane through point with normal.

    Takes V (n, 3), F (m, 3), point (3,), normal (3,), ids (n,) welded position
    ids (default: weld(V)). Returns (loops, area): a list of Loop and the total
    signed area. Vertices exactly on the plane count as above it, so every
    crossing lies strictly inside a mesh edge and the cut of a closed manifold
    is a set of closed loops. Each segment is oriented by its triangle's normal
    (interior on the left seen from +normal), so outer loops of a closed,
    outward-oriented mesh have positive area and holes negative."""
    if ids is None:
        ids = weld(V)
    n = np.asarray(normal, dtype=np.float64)
    n = n / np.linalg.norm(n)
    p0 = np.asarray(point, dtype=np.float64)
    d = (V - p0) @ n
    above = d >= 0
    a = above[F]
    T = F[a.any(axis=1) & ~a.all(axis=1)]
    if len(T) == 0:
        return [], 0.0
    # Each crossing triangle has exactly two crossing edges (of the three).
    e_from = T
    e_to = np.roll(T, -1, axis=1)
    # Points on the crossing edges are computed from the lower welded id, so
    # both triangles of an edge produce the same point.
    swap = ids[e_from] > ids[e_to]
    lo = np.where(swap, e_to, e_from)
    hi = np.where(swap, e_from, e_to)
    sel = np.argwhere(above[e_from] != above[e_to])  # (tri, edge) rows, two per triangle
    lo_s, hi_s = lo[sel[:, 0], sel[:, 1]], hi[sel[:, 0], sel[:, 1]]
    t = d[lo_s] / (d[lo_s] - d[hi_s])
    pts = V[lo_s] + t[:, None] * (V[hi_s] - V[lo_s])
    # Segment ends: index into the crossing-point arrays.
    end0, end1 = np.arange(0, len(pts), 2), np.arange(1, len(pts), 2)
    tn = np.cross(V[T[:, 1]] - V[T[:, 0]], V[T[:, 2]] - V[T[:, 0]])
    flip = np.einsum("ij,ij->i", pts[end1] - pts[end0], np.cross(n, tn)) < 0
    end0[flip], end1[flip] = end1[flip], end0[flip].copy()
    e1, e2 = plane_basis(n)
    x, y = pts @ e1, pts @ e2
    seg_area = 0.5 * (x[end0] * y[end1] - x[end1] * y[end0])
    key = ids[lo_s] * (int(ids.max()) + 1) + ids[hi_s]  # one number per welded edge
    loops = []
    for order, closed in chain(key[end0], key[end1]):
        # order: [(segment, end it is entered from)], in walking order.
        idx = [end0[order[0][0]] if order[0][1] == 0 else end1[order[0][0]]]
        idx += [end1[s] if e == 0 else end0[s] for s, e in order]
        idx = np.asarray(idx)
        # The oriented segments' shoelace sum, whichever way the walk went.
        area = float(sum(seg_area[s] for s, _ in order))
        loops.append(Loop(pts[idx], closed, area, lo_s[idx], hi_s[idx], t[idx]))
    return loops, float(seg_area.sum())


def chain(k0, k1):
    """Joins segments that share an end key into polylines, undirected, so a
    badly oriented or open mesh still gives its pieces. Returns a list of
    ([(segment, end entered from)], closed)."""
    at = {}
    for i in range(len(k0)):
        at.setdefault(int(k0[i]), []).append((i, 0))
        at.setdefault(int(k1[i]), []).append((i, 1))
    used = np.zeros(len(k0), dtype=bool)
    ends = (k0, k1)

    def walk(i, end):
        out = []
        while True:
            k = int(ends[end][i])
            nxt = [(j, e) for j, e in at[k] if not used[j]]
            if not nxt:
                return out, k
            j, e = nxt[0]
            used[j] = True
            out.append((j, e))
            i, end = j, 1 - e

    pieces = []
    for start in range(len(k0)):
        if used[start]:
            continue
        used[start] = True
        fwd, kf = walk(start, 1)
        bwd, kb = walk(start, 0)
        order = [(j, 1 - e) for j, e in reversed(bwd)] + [(start, 0)] + fwd
        pieces.append((order, kf == kb and len(order) > 2))
    return pieces


def plane_basis(n, up=(0.0, 1.0, 0.0)):
    """Orthonormal (e1, e2) spanning the plane with unit normal n, e1 x e2 = n;
    e2 follows the projection of up where that is well defined."""
    n = np.asarray(n, dtype=np.float64)
    up = np.asarray(up, dtype=np.float64)
    e2 = up - (up @ n) * n
    if np.linalg.norm(e2) < 0.3:
        for cand in ((0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)):
            c = np.asarray(cand)
            e2 = c - (c @ n) * n
            if np.linalg.norm(e2) >= 0.3:
                break
    e2 = e2 / np.linalg.norm(e2)
    e1 = np.cross(e2, n)
    return e1, e2


def winds_around(P2, q):
    """True when the closed 2D polyline P2 (k, 2) winds around the point q."""
    x, y = P2[:, 0] - q[0], P2[:, 1] - q[1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    side = x * y1 - x1 * y
    w = np.sum((y <= 0) & (y1 > 0) & (side > 0)) - np.sum((y > 0) & (y1 <= 0) & (side < 0))
    return w != 0


def loop_around(loops, point, normal):
    """The smallest closed loop of a section that winds around point, or None."""
    e1, e2 = plane_basis(normal)
    q = np.array([point @ e1, point @ e2])
    best = None
    for lp in loops:
        if lp.closed and winds_around(np.stack([lp.points[:-1] @ e1, lp.points[:-1] @ e2], axis=1), q):
            if best is None or lp.perimeter() < best.perimeter():
                best = lp
    return best


def sphere_directions(count):
    """About count unit vectors spread over the upper hemisphere (Fibonacci)."""
    i = np.arange(count) + 0.5
    z = i / count
    phi = i * math.pi * (3.0 - math.sqrt(5.0))
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def thinnest_cut(V, F, point, ids):
    """The unit normal of the plane through point whose loop around point has
    the smallest perimeter, and that loop: across a straight limb, the cut
    perpendicular to it wherever point is inside. Returns (None, None) when no
    plane gives a loop around point (point outside the mesh)."""

    sub = F

    def score(nrm):
        lp = loop_around(section(V, sub, point, nrm, ids)[0], point, nrm)
        return (math.inf, None) if lp is None else (lp.perimeter(), lp)

    best_n, (best_s, best_lp) = None, (math.inf, None)
    for c in np.eye(3):
        s, lp = score(c)
        if s < best_s:
            best_n, best_s, best_lp = c, s, lp
    if best_n is not None:
        # A loop around point of perimeter P lies within P / 2 of it: only
        # triangles that reach that ball can make a better one.
        near = np.linalg.norm(V - point, axis=1) < 0.5 * best_s
        edge = np.linalg.norm(V[F] - V[np.roll(F, 1, axis=1)], axis=2).max(axis=1)
        d_min = np.linalg.norm(V[F] - point, axis=2).min(axis=1)
        sub = F[near[F].any(axis=1) | (d_min < 0.5 * best_s + edge)]
    for c in sphere_directions(120):
        s, lp = score(c)
        if s < best_s:
            best_n, best_s, best_lp = c, s, lp
    if best_n is None:
        return None, None
    rng = np.random.default_rng(0)  # fixed: the same picture every run
    for spread in (0.1, 0.03, 0.01):
        local = best_n + spread * rng.standard_normal((24, 3))
        for c in local / np.linalg.norm(local, axis=1, keepdims=True):
            s, lp = score(c)
            if s < best_s:
                best_n, best_s, best_lp = c, s, lp
    return best_n / np.linalg.norm(best_n), best_lp


def vertex_strain(V, rest, F):
    """Per vertex, the largest relative length change |l / l_rest - 1| of its edges."""
    E = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    l0 = np.linalg.norm(rest[E[:, 0]] - rest[E[:, 1]], axis=1)
    l1 = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)
    s = np.where(l0 > 0, np.abs(l1 / np.where(l0 > 0, l0, 1.0) - 1.0), 0.0)
    out = np.zeros(len(V))
    np.maximum.at(out, E[:, 0], s)
    np.maximum.at(out, E[:, 1], s)
    return out


def fit_plane(P):
    """Least-squares plane of points P (k, 3): (centroid, unit normal)."""
    c = P.mean(axis=0)
    _, _, vt = np.linalg.svd(P - c)
    return c, vt[2]


def kabsch(A, B):
    """Rigid (R, t) with R A_i + t closest to B_i in least squares, and the RMS
    residual."""
    ca, cb = A.mean(axis=0), B.mean(axis=0)
    U, _, Vt = np.linalg.svd((A - ca).T @ (B - cb))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    t = cb - R @ ca
    rms = float(np.sqrt(np.mean(np.sum((A @ R.T + t - B) ** 2, axis=1))))
    return R, t, rms


def rotation_angle_axis(R):
    """(angle in radians, unit axis) of a rotation matrix."""
    angle = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0)))
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if np.linalg.norm(axis) < 1e-9:  # 0 or 180 degrees: the eigenvector of eigenvalue 1
        w, v = np.linalg.eigh(R + R.T)
        axis = v[:, int(np.argmax(w))]
    return angle, axis / np.linalg.norm(axis)


def auto_planes(ref_V, F, ids, rest_V, disp):
    """Sections where the reference deforms most: {"across": plane, "profile":
    plane}, each (point, normal, motion) or missing; motion (R, t, how) moves
    the rest pose onto the reference near the plane, or None.

    With a rest pose: the vertices whose edges stretch or shrink most from rest
    to the reference (the blend region of a joint, whatever the correction
    did) give a point; the thinnest rest-pose cut through it (limbs are
    straight at rest) gives a ring of material points; the plane fitted to that
    ring in the reference pose is the first section, across the joint (at an
    LBS elbow the mitre plane). When the two sides of the joint (the rest
    vertices one to two ring radii either side of the cut) turn against each
    other by more than 10 degrees about an axis over 45 degrees away from the
    limb's, the joint bends: the profile section goes through the joint,
    normal to that hinge axis. Without a rest pose: the thinnest cut of the
    reference itself through the centroid of the vertices that moved most
    (|u| >= half the largest) is "across"."""
    if rest_V is not None:
        strain = vertex_strain(ref_V, rest_V, F)
        if strain.max() > 1e-9:
            p_rest = rest_V[strain >= 0.5 * strain.max()].mean(axis=0)
            n_rest, ring = thinnest_cut(rest_V, F, p_rest, weld(rest_V))
            if ring is not None:
                radius = math.sqrt(abs(ring.area) / math.pi)
                posed_ring = ring.carry(ref_V)
                point, normal = fit_plane(posed_ring)
                R, t, _ = kabsch(ring.points, posed_ring)
                planes = {"across": (point, normal, (R, t, "ring aligned")), "radius": radius}
                c_rest = ring.points.mean(axis=0)
                d = (rest_V - c_rest) @ n_rest
                near = np.linalg.norm((rest_V - c_rest) - d[:, None] * n_rest, axis=1) < 3 * radius
                a = near & (d > radius) & (d < 2 * radius)
                b = near & (d < -radius) & (d > -2 * radius)
                if a.sum() >= 4 and b.sum() >= 4:
                    Ra, ta, _ = kabsch(rest_V[a], ref_V[a])
                    Rb, tb, _ = kabsch(rest_V[b], ref_V[b])
                    angle, hinge = rotation_angle_axis(Rb @ Ra.T)
                    limb = Ra @ n_rest
                    if angle > math.radians(10) and abs(hinge @ limb) < math.cos(math.radians(45)):
                        # Rest pose moved with the side that moved less (the parent, usually).
                        moved = [rotation_angle_axis(Ra)[0], rotation_angle_axis(Rb)[0]]
                        R, t = (Ra, ta) if moved[0] <= moved[1] else (Rb, tb)
                        planes["profile"] = (point, hinge, (R, t, "parent aligned"))
                return planes
    umax = np.max(np.stack(disp), axis=0)
    if umax.max() > 0:
        point = ref_V[umax >= 0.5 * umax.max()].mean(axis=0)
        nrm, _ = thinnest_cut(ref_V, F, point, ids)
        if nrm is not None:
            return {"across": (point, nrm, None)}
    return {}


# ---------------------------------------------------------------------------
# Rendering


# Light grey (no displacement, like the grey reference) through yellow and
# orange to dark red: the corrected region stands out, zero blends in.
U_CMAP = LinearSegmentedColormap.from_list(
    "u", ["#d0d0d0", "#fee391", "#fe9929", "#d7301f", "#7f0000"])
LINE_COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]


def nice_step(vmax, levels):
    """The round step (1, 2, 2.5 or 5 times a power of ten) that splits
    [0, vmax] into the count of steps nearest to levels (fewer on a tie)."""
    e = 10.0 ** math.floor(math.log10(vmax / levels))
    steps = [m * e for m in (1.0, 2.0, 2.5, 5.0, 10.0)]
    return min(steps, key=lambda s: (abs(math.ceil(vmax / s - 1e-9) - levels), -s))


def camera(elev_deg, azim_deg):
    """(right, up, towards viewer) unit vectors of an orthographic camera."""
    el, az = math.radians(elev_deg), math.radians(azim_deg)
    c = np.array([math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)])
    r = np.cross([0.0, 1.0, 0.0], c)
    if np.linalg.norm(r) < 1e-9:
        r = np.array([1.0, 0.0, 0.0])
    r /= np.linalg.norm(r)
    u = np.cross(c, r)
    return r, u, c


def is_closed(F, ids):
    """True when every welded edge has exactly two triangles, used once each
    way (a closed, consistently oriented surface)."""
    E = ids[np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])]
    fwd = E[:, 0] * (int(ids.max()) + 1) + E[:, 1]
    bwd = E[:, 1] * (int(ids.max()) + 1) + E[:, 0]
    u, counts = np.unique(fwd, return_counts=True)
    return bool(np.all(counts == 1) and np.array_equal(u, np.unique(bwd)))


def draw_mesh(ax, V, F, cam, values, norm, cmap, grey, cull):
    """Painter's algorithm: triangles projected orthographically, sorted back to
    front, flat Lambert-shaded (two-sided, light from the upper left of the
    camera) and coloured by the mean of their vertices' values (or grey).
    cull: skip triangles facing away (right for closed surfaces, and half the
    drawing)."""
    r, u, c = cam
    xy = np.stack([V @ r, V @ u], axis=1)
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    if cull:
        front = fn @ c > 0
        F, fn = F[front], fn[front]
    order = np.argsort((V @ c)[F].sum(axis=1))
    ln = np.linalg.norm(fn, axis=1)
    fn = fn / np.where(ln > 0, ln, 1.0)[:, None]
    light = c + 0.7 * u - 0.5 * r
    light /= np.linalg.norm(light)
    shade = 0.28 + 0.72 * np.abs(fn @ light)
    rgb = np.full((len(F), 3), 0.80) if grey else cmap(norm(values[F].mean(axis=1)))[:, :3]
    rgb = np.clip(rgb * shade[:, None], 0.0, 1.0)[order]
    # Edges in the face colour close the antialiasing hairlines between faces.
    ax.add_collection(PolyCollection(xy[F[order]], facecolors=rgb, edgecolors=rgb, linewidths=0.3))


def cmd_frames(args):
    panels = [parse_pair(p) for p in args.bakes]

    def load(path):
        if os.path.isfile(path):
            return path, read_obj(path)
        _, obj = resolve_frame(path, args.frame, args.time)
        return obj, read_obj(obj)

    meshes = []
    for label, path in panels:
        obj, (V, F) = load(path)
        meshes.append((label, obj, V, F))
    ref_index = 0
    if args.reference:
        want = os.path.normpath(args.reference)
        matches = [i for i, (l, p) in enumerate(panels) if os.path.normpath(p) == want or l == args.reference]
        if matches:
            ref_index = matches[0]
            ref_label, ref_obj, ref_V, ref_F = meshes[ref_index]
        else:
            ref_obj, (ref_V, ref_F) = load(args.reference)
            ref_label, ref_index = os.path.basename(want), None
    else:
        ref_label, ref_obj, ref_V, ref_F = meshes[0]

    def check_same(obj, V, F):
        if V.shape != ref_V.shape or not np.array_equal(F, ref_F):
            raise InputError(f"{obj}: {len(V)} vertices / {len(F)} triangles differ from the reference {ref_obj} "
                             f"({len(ref_V)} / {len(ref_F)}): not bakes of the same input")

    for _, obj, V, F in meshes:
        check_same(obj, V, F)
    # The rest pose: given, else frame 0 of the reference bake when it has one.
    rest_path = args.rest_obj or (os.path.join(args.rest, "frame_0000.obj") if args.rest else None)
    rest_label = "rest"
    if rest_path is None and not args.no_rest:
        cand = os.path.join(os.path.dirname(ref_obj), "frame_0000.obj")
        if os.path.isfile(cand) and os.path.abspath(cand) != os.path.abspath(ref_obj):
            rest_path, rest_label = cand, "frame 0"
    rest_V = None
    if rest_path:
        rest_V, rest_F = read_obj(rest_path)
        check_same(rest_path, rest_V, rest_F)

    ids = weld(ref_V)
    closed = is_closed(ref_F, ids)
    disp = [np.linalg.norm(V - ref_V, axis=1) for _, _, V, _ in meshes]
    umax = max(float(d.max()) for d in disp)
    if args.vmax == "max":
        vmax = umax
    elif args.vmax:
        vmax = parse_floats(args.vmax, (1,), "--vmax")[0]
    else:
        # A few vertices (a cap centre, say) may move far more than the rest:
        # the 99th percentile of the vertices that moved keeps the pattern of
        # the others readable.
        moved = [d[d > 1e-12 * umax] for d in disp]
        vmax = max((float(np.percentile(m, 99)) for m in moved if len(m)), default=umax)
    vmax = vmax if vmax > 0 else 1.0
    if args.levels > 0:
        # Stepped scale with round steps: bands read off the colour bar, and
        # PNG palettes stay small.
        step = nice_step(vmax, args.levels)
        levels = max(1, int(math.ceil(vmax / step - 1e-9)))
        bounds = step * np.arange(levels + 1)
        norm = BoundaryNorm(bounds, levels, clip=True)
        cmap = U_CMAP.resampled(levels)
    else:
        norm, cmap = Normalize(0.0, vmax, clip=True), U_CMAP
    cam = camera(*parse_floats(args.view, (2,), "--view"))

    planes = []
    if not args.no_section:
        auto = None
        for spec in args.section_plane or ["auto"]:
            window = None
            if spec in ("auto", "across", "profile"):
                if auto is None:
                    auto = auto_planes(ref_V, ref_F, ids, rest_V, disp)
                key = ("profile" if "profile" in auto else "across") if spec == "auto" else spec
                found = [auto.get(key)]
                if key == "profile" and found[0] is not None:
                    window = 3.0 * auto["radius"]  # the joint, not the whole limb
                if found[0] is None and spec != "auto":
                    print(f"render_compare: no {spec} section found (no rest pose, or the joint does not bend)",
                          file=sys.stderr)
                if found == [None]:
                    found = [(0.5 * (ref_V.min(axis=0) + ref_V.max(axis=0)), cam[2], None)] if spec == "auto" else []
            else:
                vals = parse_floats(spec, (3, 6), "--section-plane")
                if len(vals) == 6:
                    if np.linalg.norm(vals[3:]) == 0:
                        raise InputError("--section-plane: the normal is zero")
                    found = [(np.array(vals[:3]), np.array(vals[3:]), None)]
                else:
                    nrm, _ = thinnest_cut(ref_V, ref_F, np.array(vals), ids)
                    if nrm is None:
                        raise InputError(f"--section-plane {spec}: the point is not inside the reference mesh; "
                                         "give a normal too")
                    found = [(np.array(vals), nrm, None)]
            for point, nrm, motion in found:
                nrm = nrm / np.linalg.norm(nrm)
                if nrm @ cam[2] < 0:
                    nrm = -nrm  # seen from the camera side: left and right as in the surface panels
                planes.append((point, nrm, motion, args.section_window or window))

    W, H = [float(v) for v in args.size.lower().split("x")]
    dpi = args.dpi
    fig = plt.figure(figsize=(W / dpi, H / dpi), dpi=dpi)
    n_s, n_c = len(meshes), len(planes)
    # Room for three lines of panel title (and the figure title), in pixels.
    top = 1.0 - (56.0 + (26.0 if args.title else 4.0)) * (dpi / 100.0) / H
    if args.title:
        fig.suptitle(args.title, fontsize=11)
    # Surfaces and their colour bar on the left, sections on the right.
    split = n_s / (n_s + args.section_width * n_c)
    gs = fig.add_gridspec(2, n_s, height_ratios=[1.0, 0.035], left=0.005, right=split - 0.005 * (n_c > 0),
                          top=top, bottom=0.08, wspace=0.02, hspace=0.1)
    all_xy = np.concatenate([np.stack([V @ cam[0], V @ cam[1]], axis=1) for _, _, V, _ in meshes])
    lo, hi = all_xy.min(axis=0), all_xy.max(axis=0)
    pad = 0.03 * float((hi - lo).max())
    if args.focus:
        # Zoom on the first section's point (or the centre of the largest |u|).
        if planes:
            c3 = planes[0][0]
        else:
            umax = np.max(np.stack(disp), axis=0)
            c3 = ref_V[umax >= 0.5 * umax.max()].mean(axis=0) if umax.max() > 0 else ref_V.mean(axis=0)
        c2 = np.array([c3 @ cam[0], c3 @ cam[1]])
        lo, hi, pad = c2 - args.focus, c2 + args.focus, 0.0
    for i, (label, obj, V, F) in enumerate(meshes):
        ax = fig.add_subplot(gs[0, i])
        is_ref = i == ref_index
        draw_mesh(ax, V, F, cam, disp[i], norm, cmap, grey=is_ref, cull=closed)
        for point, nrm, _, _ in planes:
            loops, _ = section(V, F, point, nrm, ids)
            segs = [np.stack([lp.points @ cam[0], lp.points @ cam[1]], axis=1) for lp in loops]
            ax.add_collection(LineCollection(segs, colors="k", linewidths=0.6, alpha=0.7, linestyles=(0, (3, 2))))
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
        ax.set_axis_off()
        sub = "reference (grey)" if is_ref else f"max |u| {disp[i].max():.3g}"
        drift = frame_drift(obj)
        if drift is not None:
            sub += f"\nvolume drift {100 * drift:+.2g}%" if drift != 0 else "\nvolume drift 0%"
        ax.set_title(f"{label}\n{sub}", fontsize=9, linespacing=1.3)
    cax = fig.add_subplot(gs[1, :])
    cb = fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), cax=cax, orientation="horizontal",
                      extend="max" if umax > vmax * (1 + 1e-9) else "neither")
    if args.levels > 0:
        # Ticks on round multiples of the step, at most about 8.
        every = next(k for k in (1, 2, 4, 5, 10, 20, 25, 50, 100) if levels / k <= 8 or k == 100)
        cb.set_ticks(bounds[::every])
        cb.ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%.3g"))
    cb.set_label(f"|u| = |p - p({ref_label})|, scene units" + (
        f" (top colour: {vmax:.3g} and more, up to {umax:.3g})" if umax > vmax * (1 + 1e-9) else ""), fontsize=8)
    cb.ax.tick_params(labelsize=7)
    if n_c:
        n_legend = len(meshes) + (ref_index is None) + (rest_V is not None)
        legend_h = min(0.4, (14.0 * n_legend + 6.0) / H)
        gs2 = fig.add_gridspec(2, n_c, left=split + 0.035, right=0.99, top=top - 0.02, bottom=0.01, wspace=0.25,
                               hspace=0.08, height_ratios=[top - 0.03 - legend_h - 0.06, legend_h])
        for j, (point, nrm, motion, window) in enumerate(planes):
            lax = fig.add_subplot(gs2[1, j])
            lax.set_axis_off()
            draw_sections(fig.add_subplot(gs2[0, j]), lax, meshes, ref_index, (ref_label, ref_V), ids, point, nrm,
                          cam, (rest_label, rest_V, motion), window)
    return fig


def frame_drift(obj):
    """Volume drift of the frame an OBJ holds, from the volume.csv beside it:
    exact_drift (the exact volume) when present, else corrected_drift; None if unknown."""
    m = re.fullmatch(r"frame_(\d+)\.obj", os.path.basename(obj))
    rep_path = os.path.join(os.path.dirname(obj), "volume.csv")
    if not m or not os.path.isfile(rep_path):
        return None
    rep = read_csv(rep_path)
    rows = np.nonzero(rep.get("frame", np.array([])) == int(m.group(1)))[0]
    if len(rows) == 0:
        return None
    for col in ("exact_drift", "corrected_drift", "skinned_drift"):
        if col in rep and np.isfinite(rep[col][rows[0]]):
            return float(rep[col][rows[0]])
    return None


def draw_sections(ax, lax, meshes, ref_index, ref, ids, point, nrm, cam, rest, window):
    """One 2D panel: the sections of every bake by one plane, overlaid, in the
    plane's own coordinates (seen from the camera side; legend in lax), and the
    rest pose's section. rest = (label, V or None, motion): motion (R, t, how)
    moves the rest pose onto the reference (from auto_planes); without one,
    the best rigid motion of the material points of the reference's loop
    around point, so a joint's rest cross-section sits on its posed one; when
    no rigid motion fits them (the cut runs along a bent limb), none. The rest
    pose is cut by the plane moved back by that motion, and moved forward.
    window: half-size of the view around point, or None for everything.
    Loops with negative area (the surface folded inside out there) are drawn
    dash-dotted."""
    e1, e2 = plane_basis(nrm, up=cam[1])
    F = meshes[0][3]
    ref_label, ref_V = ref
    ref_loops, ref_area = section(ref_V, F, point, nrm, ids)
    entries = []  # (label, curves, area, style); drawn in this order
    rest_label, rest_V, motion = rest
    if rest_V is not None and ref_loops:
        if motion is None:
            core = loop_around(ref_loops, point, nrm)
            fit = [core] if core is not None else ref_loops
            posed = np.concatenate([lp.points for lp in fit])
            R, t, rms = kabsch(np.concatenate([lp.carry(rest_V) for lp in fit]), posed)
            motion = (R, t, "aligned") if rms < 0.05 * float(np.ptp(posed, axis=0).max()) else None
        R, t, how = motion if motion else (np.eye(3), np.zeros(3), "same plane")
        # Plane x.n = p.n in posed space is (R y + t).n = p.n in rest space.
        loops, area = section(rest_V, F, R.T @ (point - t), R.T @ nrm, weld(rest_V))
        entries.append((f"{rest_label}, {how}", [(lp.points @ R.T + t, lp.area) for lp in loops], area,
                        dict(color="0.55", lw=1.4, ls=":"), True))
    others = [(label, V) for i, (label, _, V, _) in enumerate(meshes) if i != ref_index]
    # Thick to thin, so curves that coincide still show every colour.
    widths = np.linspace(3.0, 1.2, len(others)) if len(others) > 1 else [1.6]
    for k, (label, V) in enumerate(others):
        loops, area = section(V, F, point, nrm, ids)
        style = dict(color=LINE_COLOURS[k % len(LINE_COLOURS)], lw=float(widths[k]), ls="-", alpha=0.9)
        entries.append((label, [(lp.points, lp.area) for lp in loops], area, style, False))
    entries.append((ref_label, [(lp.points, lp.area) for lp in ref_loops], ref_area,
                    dict(color="k", lw=1.0, ls="--"), False))
    base = entries[0][2] if entries[0][4] else None
    handles = {}
    for label, curves, area, style, is_rest in entries:
        for c, a in curves:
            st = dict(style, ls="-.") if a < 0 and style["ls"] == "-" else style
            ax.plot(c @ e1, c @ e2, solid_capstyle="round", **st)
    # Legend in panel order: rest, reference, the others.
    order = [e for e in entries if e[4]] + [entries[-1]] + [e for e in entries[:-1] if not e[4]]
    for label, curves, area, style, is_rest in order:
        loops = f", {len(curves)} loops" if len(curves) > 1 else ""
        text = f"{label}: area {area:.4g}{loops}" if curves else f"{label}: no section"
        if base and not is_rest and curves:
            text += f" = {area / base:.3f} x rest"
        (handles[text],) = lax.plot([], [], **style)
    lax.legend(list(handles.values()), list(handles.keys()), fontsize=7, loc="upper center", frameon=False,
               handlelength=2.5, borderaxespad=0.0)
    if window:
        q = np.array([point @ e1, point @ e2])
        ax.set_xlim(q[0] - window, q[0] + window)
        ax.set_ylim(q[1] - window, q[1] + window)
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, lw=0.3, color="0.88")
    ax.tick_params(labelsize=7)
    p = ", ".join(f"{v:.3g}" for v in np.round(point, 3) + 0.0)
    nn = ", ".join(f"{v:.2f}" for v in np.round(nrm, 2) + 0.0)
    ax.set_title(f"section: point ({p})\nnormal ({nn}); areas signed", fontsize=8, linespacing=1.3)


# ---------------------------------------------------------------------------
# Drift plots


def is_corrected(rep):
    """False for a bake that moved nothing (--correction none): its corrected
    drift is its skinned drift and no vertex moved, so it is no "corrected" curve."""
    same = np.allclose(rep["corrected_drift"], rep["skinned_drift"], rtol=0, atol=0, equal_nan=True)
    moved = "max_displacement" in rep and bool(np.any(np.nan_to_num(rep["max_displacement"]) != 0))
    return moved or not same


def drift_label(label, rep):
    """The legend entry of a bake's written drift: "volskin: corrected", or
    "plain LBS (uncorrected)" for a bake that corrected nothing."""
    return f"{label}: corrected" if is_corrected(rep) else f"{label} (uncorrected)"


def cmd_drift(args):
    series = [(label, read_csv(path), path) for label, path in map(parse_pair, args.reports)]
    for label, rep, path in series:
        missing = [c for c in ("frame", "time", "skinned_drift", "corrected_drift") if c not in rep]
        if missing:
            raise InputError(f"{path}: missing column(s) {', '.join(missing)}")
    W, H = [float(v) for v in args.size.lower().split("x")]
    fig = plt.figure(figsize=(W / args.dpi, H / args.dpi), dpi=args.dpi)
    n = 1 if args.no_log else 2
    axes = fig.subplots(1, n, squeeze=False)[0]
    xkey = args.x
    xlabel = "time (s)" if xkey == "time" else "frame"
    colours = {label: LINE_COLOURS[k % len(LINE_COLOURS)] for k, (label, _, _) in enumerate(series)}
    # Bakes of one input with one skinning share their skinned curve: draw each
    # distinct curve once, black when all share it.
    groups = []
    for label, rep, _ in series:
        for g in groups:
            if len(g[1]["skinned_drift"]) == len(rep["skinned_drift"]) and np.allclose(
                    g[1]["skinned_drift"], rep["skinned_drift"], rtol=1e-12, atol=1e-15, equal_nan=True):
                g[0].append(label)
                break
        else:
            groups.append(([label], rep))
    ax = axes[0]
    for label, rep, _ in series:
        if is_corrected(rep):  # an uncorrected bake is its skinned (dashed) curve
            ax.plot(rep[xkey], 100 * rep["corrected_drift"], color=colours[label], ls="-", lw=1.5,
                    label=drift_label(label, rep))
    for labels, rep in groups:
        colour = "k" if len(groups) == 1 else colours[labels[0]]
        ax.plot(rep[xkey], 100 * rep["skinned_drift"], color=colour, ls="--", lw=1.1, zorder=3,
                label="skinned" + ("" if len(groups) == 1 else f" ({', '.join(labels)})"))
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel(xlabel, fontsize=8)
    ax.set_ylabel("volume drift V / V_target - 1 (%)", fontsize=8)
    ax.set_title("volume drift: skinned (dashed), corrected (solid)", fontsize=9)
    ax.tick_params(labelsize=7)
    ax.grid(True, lw=0.3, color="0.88")
    ax.legend(fontsize=7, frameon=False)
    if n == 2:
        ax = axes[1]
        floor = args.floor
        below = False
        for label, rep, _ in series:
            x = rep[xkey]
            y = np.abs(rep["corrected_drift"])
            ok = np.isfinite(y)
            small = ok & (y < floor)
            below |= bool(small.any())
            ax.semilogy(x[ok], np.maximum(y[ok], floor), color=colours[label], lw=1.3,
                        label=label if is_corrected(rep) else drift_label(label, rep))
            if "exact_drift" in rep:
                ye = np.abs(rep["exact_drift"])
                oke = np.isfinite(ye)
                below |= bool((oke & (ye < floor)).any())
                ax.semilogy(x[oke], np.maximum(ye[oke], floor), color=colours[label], ls="none", marker="x",
                            ms=3.5, mew=0.8)
        ax.axhline(np.finfo(float).eps, color="0.5", lw=0.8, ls=":")
        ax.text(0.01, np.finfo(float).eps, "2^-52", fontsize=7, color="0.4", va="bottom", ha="left",
                transform=ax.get_yaxis_transform())
        ax.set_xlabel(xlabel, fontsize=8)
        ax.set_ylabel("|drift| (fraction, log scale)", fontsize=8)
        title = "|corrected drift| (lines), |exact drift| of the written frame (x)"
        if below:
            title += f"\nvalues below {floor:g} (exact zeros) drawn at {floor:g}"
        ax.set_title(title, fontsize=9, linespacing=1.3)
        ax.tick_params(labelsize=7)
        ax.grid(True, lw=0.3, color="0.88", which="major")
        ax.legend(fontsize=7, frameon=False, loc="center right")
    if args.title:
        fig.suptitle(args.title, fontsize=11)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------


def save_png(fig, path, dpi, quantize):
    """Writes the figure as PNG; with quantize, as a 256-colour palette image
    (several times smaller, visually the same for these flat-shaded plots)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    data = buf.getvalue()
    if quantize:
        try:
            from PIL import Image

            img = Image.open(io.BytesIO(data)).convert("RGB")
            out = io.BytesIO()
            img.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(
                out, format="PNG", optimize=True)
            data = out.getvalue()
        except ImportError:
            pass
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "wb") as fh:
        fh.write(data)
    return len(data)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p, size):
        p.add_argument("--out", required=True, help="PNG to write")
        p.add_argument("--title", help="figure title")
        p.add_argument("--size", default=size, help=f"W x H in pixels (default {size})")
        p.add_argument("--dpi", type=float, default=100.0, help="dots per inch (default 100)")
        p.add_argument("--no-quantize", action="store_true", help="full-colour PNG instead of a 256-colour palette")

    f = sub.add_parser("frames", help="shaded frames side by side, coloured by |u|, with cross-sections")
    common(f, "1200x500")
    f.add_argument("bakes", nargs="+", metavar="LABEL=DIR", help="bake folder (or one .obj file) per panel")
    f.add_argument("--frame", type=int, default=-1,
                   help="frame number K (negative: from the end; default -1, the last)")
    f.add_argument("--time", type=float, help="instead of --frame: the frame nearest this time in DIR/volume.csv")
    f.add_argument("--reference", help="bake (folder or .obj; or a panel's label) |u| is measured from "
                   "(default: the first panel)")
    f.add_argument("--view", default="-25,30", help="camera elevation,azimuth in degrees; write --view=-10,20 "
                   "when it starts with a minus (default -25,30: from below the front, which shows an elbow "
                   "bending up in the XY plane in profile together with its outer side)")
    f.add_argument("--focus", type=float, metavar="R", help="zoom the surface panels to R scene units around "
                   "the first section's point")
    f.add_argument("--levels", type=int, default=12, help="colour steps in the |u| scale (0: continuous; default 12)")
    f.add_argument("--vmax", help="top of the |u| colour scale: a number, or max for the largest |u| "
                   "(default: the largest 99th percentile over the panels of the |u| that are not 0)")
    f.add_argument("--section-plane", action="append", metavar="PLANE",
                   help="a section panel; repeat for more. PX,PY,PZ,NX,NY,NZ: the plane through that point with "
                   "that normal; PX,PY,PZ: the thinnest cut through the point; across: across the joint that "
                   "deforms most (see auto_planes); profile: through that joint, normal to its hinge axis, when "
                   "it bends; auto (default): profile where the joint bends, else across")
    f.add_argument("--section-window", type=float, help="half-size of the section view around the plane's point, "
                   "scene units (default: all of the section; 3 joint radii for the automatic profile)")
    f.add_argument("--section-width", type=float, default=1.0, help="section panel width relative to a surface panel")
    f.add_argument("--no-section", action="store_true", help="surfaces only")
    f.add_argument("--rest", metavar="DIR", help="draw the rest pose section too, from DIR/frame_0000.obj")
    f.add_argument("--rest-obj", metavar="FILE", help="draw the rest pose section too, from this OBJ")
    f.add_argument("--no-rest", action="store_true", help="do not use frame 0 of the reference bake as the rest pose")

    d = sub.add_parser("drift", help="volume drift per frame from volume.csv files")
    common(d, "1200x450")
    d.add_argument("reports", nargs="+", metavar="LABEL=CSV", help="volume.csv per label (or a bake folder)")
    d.add_argument("--x", choices=("time", "frame"), default="time", help="horizontal axis (default time)")
    d.add_argument("--no-log", action="store_true", help="omit the log10 |corrected drift| panel")
    d.add_argument("--floor", type=float, default=1e-17, help="log panel: smaller |drift| drawn at this value")

    args = ap.parse_args(argv)
    try:
        if args.cmd == "frames":
            fig = cmd_frames(args)
        else:
            args.reports = [f"{l}={os.path.join(p, 'volume.csv') if os.path.isdir(p) else p}"
                            for l, p in map(parse_pair, args.reports)]
            fig = cmd_drift(args)
        size = save_png(fig, args.out, args.dpi, not args.no_quantize)
    except InputError as e:
        print(f"render_compare: {e}", file=sys.stderr)
        return 2
    print(f"wrote {args.out} ({size} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
