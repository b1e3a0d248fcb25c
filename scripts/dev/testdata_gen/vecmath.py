"""Small double-precision math: float32 rounding, 3-vectors, quaternions [x, y, z, w]
and 4x4 matrices (row-major lists of lists; glTF stores them column-major)."""

import math
import struct


_F32 = struct.Struct('<f')


def f32(x):
    """Round a double to float32 and back; also turns -0.0 into +0.0."""
    return _F32.unpack(_F32.pack(x))[0] + 0.0


def snap(v):
    """Snap values within 1e-12 of a multiple of 2^-20 (0, 0.5, 1, 2 ...) onto it."""
    r = round(v * 1048576.0) / 1048576.0
    return (r + 0.0) if abs(r - v) < 1e-12 else v


def cos_sin_deg(deg):
    """cos and sin of an angle in degrees, exact (0, +-1) at multiples of 90 deg."""
    r = math.radians(deg)
    return snap(math.cos(r)), snap(math.sin(r))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(v):
    n = math.sqrt(dot(v, v))
    return tuple(x / n for x in v)


def quat_axis_angle(axis, deg):
    """Unit quaternion [x, y, z, w] for a rotation of `deg` degrees about a unit axis."""
    c, s = cos_sin_deg(deg / 2.0)
    return tuple(snap(a * s) + 0.0 for a in axis) + (c + 0.0,)


def quat_slerp(a, b, u):
    """glTF 2.0 Appendix C slerp: shortest path (b is negated when dot(a, b) < 0)."""
    d = dot(a, b)
    if d < 0.0:
        b, d = tuple(-x for x in b), -d
    if d > 0.9999999:
        q = tuple(x + (y - x) * u for x, y in zip(a, b))
    else:
        th = math.acos(d)
        s0, s1 = math.sin((1 - u) * th) / math.sin(th), math.sin(u * th) / math.sin(th)
        q = tuple(s0 * x + s1 * y for x, y in zip(a, b))
    return normalize(q)


def mat_identity():
    return [[1.0 if r == c else 0.0 for c in range(4)] for r in range(4)]


def mat_mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(4)) for c in range(4)] for r in range(4)]


def mat_translate(t):
    m = mat_identity()
    for i in range(3):
        m[i][3] = float(t[i])
    return m


def mat_scale(s):
    m = mat_identity()
    for i in range(3):
        m[i][i] = float(s[i])
    return m


def mat_quat(q):
    x, y, z, w = q
    m = mat_identity()
    m[0][:3] = [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)]
    m[1][:3] = [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)]
    m[2][:3] = [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]
    return m


def mat_trs(t, r, s):
    return mat_mul(mat_translate(t), mat_mul(mat_quat(r), mat_scale(s)))


def mat_inverse(m):
    """General 4x4 inverse by Gauss-Jordan elimination with partial pivoting."""
    a = [list(row) + [1.0 if r == c else 0.0 for c in range(4)] for r, row in enumerate(m)]
    for c in range(4):
        p = max(range(c, 4), key=lambda r: abs(a[r][c]))
        if abs(a[p][c]) < 1e-300:
            raise ValueError('singular matrix')
        a[c], a[p] = a[p], a[c]
        piv = a[c][c]
        a[c] = [x / piv for x in a[c]]
        for r in range(4):
            if r != c and a[r][c] != 0.0:
                f = a[r][c]
                a[r] = [x - f * y for x, y in zip(a[r], a[c])]
    return [row[4:] for row in a]


def mat_apply(m, p):
    return tuple(m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2] + m[r][3] for r in range(3))


def mat_colmajor(m):
    """Row-major 4x4 -> glTF column-major list of 16 (values snapped, -0 removed)."""
    return [snap(m[r][c]) + 0.0 for c in range(4) for r in range(4)]


def mat_from_colmajor(v):
    return [[float(v[c * 4 + r]) for c in range(4)] for r in range(4)]
