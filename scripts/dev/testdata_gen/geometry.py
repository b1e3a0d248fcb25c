"""Geometry helpers: triangle orientation, grid triangulation, the shared
cylinder / unit cube / tetrahedron, UV spheres (with their exact polyhedron
volume) and the two-joint byte weight rule."""

import math

from .vecmath import add, cos_sin_deg, cross, dot, f32, normalize, sub


def orient_outward(tris, pos, nrm):
    """Flip triangles whose geometric normal disagrees with their vertex normals."""
    out = []
    for a, b, c in tris:
        n = cross(sub(pos[b], pos[a]), sub(pos[c], pos[a]))
        m = add(add(nrm[a], nrm[b]), nrm[c])
        d = dot(n, m)
        assert abs(d) > 1e-9, 'degenerate or edge-on triangle'
        out.append((a, b, c) if d > 0 else (a, c, b))
    return out


def grid_tris(rows, cols, base=0, pole_top=False, pole_bottom=False):
    """Two triangles per grid quad (row-major vertices); drop the triangle that
    would touch two (coincident) pole vertices in the first/last row."""
    tris = []
    for i in range(rows - 1):
        for j in range(cols - 1):
            a = base + i * cols + j
            b, c = a + 1, a + cols
            d = c + 1
            if not (pole_top and i == 0):
                tris.append((a, b, d))
            if not (pole_bottom and i == rows - 2):
                tris.append((a, d, c))
    return tris


def smoothstep(e0, e1, x):
    if x <= e0:
        return 0.0
    if x >= e1:
        return 1.0
    t = (x - e0) / (e1 - e0)
    return 3 * t * t - 2 * t * t * t


CYL_SEG, CYL_RINGS, CYL_R = 24, 41, 0.25


def cylinder(rings=CYL_RINGS):
    """Closed cylinder along +X, x in [0, 2], radius 0.25, 24 segments, 41 rings.

    Vertex layout (1075 vertices):
      side  k*25 + j  (k = ring 0..40, x = f32(k/20); j = 0..24, phi = 15 deg * j;
                       j = 24 copies the position/normal of j = 0 bit for bit, u = 1)
      cap0  1025 + j  (j = 0..23, copy of side ring 0 positions, normal -X), 1049 = centre (0,0,0)
      cap1  1050 + j  (j = 0..23, copy of side ring 40 positions, normal +X), 1074 = centre (2,0,0)
    position(k, j) = (x_k, 0.25 cos(phi_j), 0.25 sin(phi_j)); normal = (0, cos phi, sin phi).
    `rings` other than 41 makes a longer or shorter tube, x in [0, (rings - 1) / 20], same layout."""
    ring = [cos_sin_deg(15.0 * j) for j in range(CYL_SEG)]
    pos, nrm, uv, ring_of = [], [], [], []
    for k in range(rings):
        x = f32(k / 20.0)
        for j in range(CYL_SEG + 1):
            c, s = ring[j % CYL_SEG]
            pos.append((x, f32(CYL_R * c), f32(CYL_R * s)))
            nrm.append((0.0, f32(c), f32(s)))
            uv.append((f32(j / 24.0), f32(k / 40.0)))
            ring_of.append(k)
    tris = grid_tris(rings, CYL_SEG + 1)
    for k, nx in ((0, -1.0), (rings - 1, 1.0)):
        base = len(pos)
        for j in range(CYL_SEG):
            c, s = ring[j]
            pos.append(pos[k * 25 + j])
            nrm.append((nx, 0.0, 0.0))
            uv.append((f32(0.5 + 0.5 * c), f32(0.5 + 0.5 * s)))
            ring_of.append(k)
        centre = len(pos)
        pos.append((f32(k / 20.0), 0.0, 0.0))
        nrm.append((nx, 0.0, 0.0))
        uv.append((0.5, 0.5))
        ring_of.append(k)
        tris += [(centre, base + j, base + (j + 1) % CYL_SEG) for j in range(CYL_SEG)]
    tris = orient_outward(tris, pos, nrm)
    return pos, nrm, uv, ring_of, tris


def ring_w_lower(k):
    """w_lower = smoothstep over x in [0.8, 1.2]; x = k/20, t = (k - 16)/8 (exact dyadic values)."""
    if k <= 16:
        return 0.0
    if k >= 24:
        return 1.0
    t = (k - 16) / 8.0
    return 3 * t * t - 2 * t * t * t


# Unit cube: vertex i = (i & 1, (i >> 1) & 1, (i >> 2) & 1).
CUBE_POS = [(float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)) for i in range(8)]
CUBE_NRM = [tuple(f32((2 * c - 1) / math.sqrt(3.0)) for c in p) for p in CUBE_POS]


def cube_tris(pos=CUBE_POS):
    tris = []
    for axis in range(3):
        for side in (0, 1):
            q = [i for i in range(8) if (i >> axis) & 1 == side]  # q00, q10, q01, q11
            tris += [(q[0], q[1], q[3]), (q[0], q[3], q[2])]
    nrm = [tuple(c - 0.5 for c in p) for p in CUBE_POS]  # orient against the unit cube's centre
    return orient_outward(tris, CUBE_POS, nrm)


CUBE_TRIS = cube_tris()
CUBE_IDX = [i for t in CUBE_TRIS for i in t]

# Tetrahedron used by hierarchy.gltf and two_skins.gltf.
TETRA_POS = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
TETRA_NRM = [tuple(f32(x) for x in normalize(sub(p, (0.25, 0.25, 0.25)))) for p in TETRA_POS]
TETRA_TRIS = orient_outward([(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)], TETRA_POS, TETRA_NRM)
TETRA_IDX = [i for t in TETRA_TRIS for i in t]


def uv_sphere(center, r, nseg, nstack):
    """UV sphere: rows i = 0..nstack (theta = 180 deg * i / nstack from +Y), columns
    j = 0..nseg (phi = 360 deg * j / nseg); column nseg and the pole rows are
    bit-identical duplicates.  Returns pos, nrm, uv, nominal y per vertex, tris."""
    cols = nseg + 1
    pos, nrm, uv, ynom = [], [], [], []
    for i in range(nstack + 1):
        ct, st = cos_sin_deg(180.0 * i / nstack)
        for j in range(cols):
            cp, sp = cos_sin_deg(360.0 * (j % nseg) / nseg)
            if i == 0 or i == nstack:
                n = (0.0, ct, 0.0)
            else:
                n = (st * cp, ct, -st * sp)
            nrm.append(tuple(f32(c) for c in n))
            pos.append(tuple(f32(center[k] + r * n[k]) for k in range(3)))
            uv.append((f32(j / nseg), f32(i / nstack)))
            ynom.append(center[1] + r * ct)
    tris = orient_outward(grid_tris(nstack + 1, cols, pole_top=True, pole_bottom=True), pos, nrm)
    return pos, nrm, uv, ynom, tris


def frustum_stack_volume(r, nseg, nstack):
    """Exact volume of the UV-sphere polyhedron: a stack of regular N-gon frusta.
    V = sum_i (y_i - y_{i+1})/3 * (N/2) sin(2pi/N) * (rho_i^2 + rho_i rho_{i+1} + rho_{i+1}^2)."""
    k = nseg / 2.0 * math.sin(2 * math.pi / nseg)
    v = 0.0
    for i in range(nstack):
        t0, t1 = math.pi * i / nstack, math.pi * (i + 1) / nstack
        y0, y1 = r * math.cos(t0), r * math.cos(t1)
        r0, r1 = r * math.sin(t0), r * math.sin(t1)
        v += (y0 - y1) / 3.0 * k * (r0 * r0 + r0 * r1 + r1 * r1)
    return v


def byte_split(w):
    """(255 - b, b) with b = floor(255 w + 0.5): two normalized ubyte weights summing to 255."""
    bb = int(math.floor(255.0 * w + 0.5))
    return 255 - bb, bb


def two_joint_bytes(ja, jb, w):
    """JOINTS_0 / normalized-ubyte WEIGHTS_0 for a blend (1-w) ja + w jb; a single
    influence is stored as [J,0,0,0] / [255,0,0,0] (zero slots name joint 0)."""
    ha, hb = byte_split(w)
    if hb == 0:
        return (ja, 0, 0, 0), (255, 0, 0, 0)
    if ha == 0:
        return (jb, 0, 0, 0), (255, 0, 0, 0)
    return (ja, jb, 0, 0), (ha, hb, 0, 0)
