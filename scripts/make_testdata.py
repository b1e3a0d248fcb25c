#!/usr/bin/env python3
"""Generate the volskin glTF 2.0 test characters into testdata/.

Usage:  python3 scripts/make_testdata.py

Python 3 standard library only.  The output is fully deterministic: running the
script twice produces byte-identical files (fixed JSON key order, Python's
shortest round-trip float repr, float32 values rounded once with struct).

Writes:
  testdata/elbow.gltf + elbow.bin   collapsing-elbow cylinder (external buffer)
  testdata/twist.glb                candy-wrapper twist, same cylinder (GLB)
  testdata/creature.gltf            3 primitives, 2 closed + 1 open (data URIs)
  testdata/features/*.gltf          one small file per loader feature
  testdata/bad/*                    malformed files, one defect each
  testdata/README.md                every file's layout and known answers

The README is generated too: after writing each file the script reads it back
with a tiny independent glTF reader (Asset, below), evaluates animation, morph
targets and linear blend skinning in double precision, asserts the
hand-derived closed-form answers, and prints the computed numbers into the
README, so the document cannot drift from the data.

Conventions: Y up, metres, right-handed, counter-clockwise front faces with
outward normals, so closed meshes have positive signed volume
V = 1/6 * sum(p1 . (p2 x p3)).  Quaternions are [x, y, z, w].
"""

import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(ROOT, 'testdata')
GENERATOR = 'volskin scripts/make_testdata.py'

# ---------------------------------------------------------------------------
# glTF constants
# ---------------------------------------------------------------------------
BYTE, UBYTE, SHORT, USHORT, UINT, FLOAT = 5120, 5121, 5122, 5123, 5125, 5126
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
COMP_FMT = {BYTE: 'b', UBYTE: 'B', SHORT: 'h', USHORT: 'H', UINT: 'I', FLOAT: 'f'}
NCOMP = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4, 'MAT4': 16}
CTYPE_NAME = {UBYTE: 'UNSIGNED_BYTE', USHORT: 'UNSIGNED_SHORT', UINT: 'UNSIGNED_INT', FLOAT: 'FLOAT'}

# Top-level glTF keys are always written in this order.
TOP_ORDER = ['asset', 'extensionsUsed', 'extensionsRequired', 'scene', 'scenes', 'nodes',
             'meshes', 'skins', 'animations', 'accessors', 'bufferViews', 'buffers']

# ---------------------------------------------------------------------------
# Small math helpers (double precision; matrices are row-major 4x4 lists)
# ---------------------------------------------------------------------------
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


# ---------------------------------------------------------------------------
# Deterministic JSON writer: dicts in insertion order (top level in TOP_ORDER),
# arrays of scalars on one line, floats as Python's shortest round-trip repr.
# ---------------------------------------------------------------------------
def _scalar(v):
    if isinstance(v, bool):
        return 'true' if v else 'false'
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError('non-finite float in JSON')
        return repr(v + 0.0)
    if isinstance(v, str):
        return json.dumps(v)
    raise TypeError(type(v))


def _dump(v, ind):
    pad = '  ' * ind
    if isinstance(v, dict):
        if not v:
            return '{}'
        items = ['%s  %s: %s' % (pad, json.dumps(k), _dump(x, ind + 1)) for k, x in v.items()]
        return '{\n' + ',\n'.join(items) + '\n' + pad + '}'
    if isinstance(v, list):
        if not v:
            return '[]'
        if all(not isinstance(x, (dict, list)) for x in v):
            return '[' + ', '.join(_scalar(x) for x in v) + ']'
        items = [pad + '  ' + _dump(x, ind + 1) for x in v]
        return '[\n' + ',\n'.join(items) + '\n' + pad + ']'
    return _scalar(v)


def dumps(doc):
    keys = [k for k in TOP_ORDER if k in doc] + [k for k in doc if k not in TOP_ORDER]
    return _dump({k: doc[k] for k in keys}, 0) + '\n'


# ---------------------------------------------------------------------------
# glTF builder: buffers, 4-byte aligned buffer views, accessors
# ---------------------------------------------------------------------------
def as_rows(rows):
    return [tuple(r) if isinstance(r, (tuple, list)) else (r,) for r in rows]


def pack_rows(rows, ctype):
    fmt = '<' + COMP_FMT[ctype] * len(rows[0])
    return b''.join(struct.pack(fmt, *r) for r in rows)


def minmax(rows):
    """Per-component min/max of float rows, as exact float32 values."""
    n = len(rows[0])
    mn = [f32(min(r[i] for r in rows)) for i in range(n)]
    mx = [f32(max(r[i] for r in rows)) for i in range(n)]
    return mn, mx


class Builder:
    """Accumulates a glTF document and its binary buffers.

    Every buffer view starts on a 4-byte boundary (zero padding in between) and
    every buffer is padded to a multiple of 4 bytes when written.  Unless a
    caller interleaves on purpose, each accessor gets its own tightly packed
    buffer view (no byteStride), which keeps the validator's stride rules happy.
    """

    def __init__(self, nbuffers=1):
        self.doc = {'asset': {'version': '2.0', 'generator': GENERATOR}}
        self.bins = [bytearray() for _ in range(nbuffers)]

    def add(self, key, obj):
        lst = self.doc.setdefault(key, [])
        lst.append(obj)
        return len(lst) - 1

    def view(self, data, target=None, stride=None, buffer=0):
        buf = self.bins[buffer]
        buf.extend(b'\0' * (-len(buf) % 4))
        v = {'buffer': buffer, 'byteOffset': len(buf), 'byteLength': len(data)}
        if stride is not None:
            v['byteStride'] = stride
        if target is not None:
            v['target'] = target
        buf.extend(data)
        return self.add('bufferViews', v)

    def accessor(self, view, ctype, atype, count, byte_offset=0, normalized=False,
                 mn=None, mx=None, sparse=None):
        a = {}
        if view is not None:
            a['bufferView'] = view
        if byte_offset:
            a['byteOffset'] = byte_offset
        a['componentType'] = ctype
        if normalized:
            a['normalized'] = True
        a['count'] = count
        a['type'] = atype
        if mn is not None:
            a['min'] = mn
            a['max'] = mx
        if sparse is not None:
            a['sparse'] = sparse
        return self.add('accessors', a)

    def data(self, rows, ctype, atype, target=None, normalized=False, bounds=False, buffer=0):
        """Pack rows into a new buffer view and return a new accessor index."""
        rows = as_rows(rows)
        assert len(rows[0]) == NCOMP[atype]
        v = self.view(pack_rows(rows, ctype), target=target, buffer=buffer)
        mn, mx = minmax(rows) if bounds else (None, None)
        return self.accessor(v, ctype, atype, len(rows), normalized=normalized, mn=mn, mx=mx)

    def ibm(self, matrices, buffer=0):
        return self.data([mat_colmajor(m) for m in matrices], FLOAT, 'MAT4', buffer=buffer)

    def times(self, ts, buffer=0):
        return self.data([f32(t) for t in ts], FLOAT, 'SCALAR', bounds=True, buffer=buffer)

    def padded_bins(self):
        return [bytes(b) + b'\0' * (-len(b) % 4) for b in self.bins]


def write_bytes(relpath, data, what):
    path = os.path.join(OUT, relpath)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, 'wb') as fh:
        fh.write(data)
    print('%-34s %7d bytes  %s' % (relpath, len(data), what))


def write_gltf(b, relpath, what, bin_names=None, bin_cut=None):
    """Write a .gltf; buffers go to external files (bin_names) or to data URIs.

    bin_cut (bad files only): None = write the external files in full; an int n
    = write them n bytes short; 'skip' = do not write them at all."""
    bins = b.padded_bins()
    b.doc['buffers'] = []
    for i, data in enumerate(bins):
        if bin_names:
            uri = bin_names[i]
            if bin_cut != 'skip':
                cut = data[:len(data) - bin_cut] if bin_cut else data
                write_bytes(os.path.join(os.path.dirname(relpath), uri), cut, 'buffer %d of %s%s' % (
                    i, relpath, (' (%d bytes short)' % bin_cut) if bin_cut else ''))
        else:
            uri = 'data:application/octet-stream;base64,' + base64.b64encode(data).decode('ascii')
        b.doc['buffers'].append({'uri': uri, 'byteLength': len(data)})
    write_bytes(relpath, dumps(b.doc).encode('utf-8'), what)


def glb_bytes(b):
    assert len(b.bins) == 1
    binc = b.padded_bins()[0]
    b.doc['buffers'] = [{'byteLength': len(binc)}]
    js = dumps(b.doc).encode('utf-8')
    js += b' ' * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(binc)
    return (struct.pack('<4sII', b'glTF', 2, total) + struct.pack('<II', len(js), 0x4E4F534A) + js +
            struct.pack('<II', len(binc), 0x004E4942) + binc)


# ---------------------------------------------------------------------------
# Independent reader + reference evaluator (used to compute README answers)
# ---------------------------------------------------------------------------
class Asset:
    """Minimal glTF reader: JSON or GLB, external / data-URI / GLB buffers,
    strided, sparse and normalized accessors."""

    def __init__(self, relpath):
        path = os.path.join(OUT, relpath)
        with open(path, 'rb') as fh:
            data = fh.read()
        glb_bin = None
        if data[:4] == b'glTF':
            _, version, length = struct.unpack_from('<4sII', data, 0)
            assert version == 2 and length == len(data)
            off, js = 12, None
            while off < length:
                clen, ctype = struct.unpack_from('<II', data, off)
                chunk = data[off + 8:off + 8 + clen]
                off += 8 + clen
                if ctype == 0x4E4F534A:
                    js = chunk
                elif ctype == 0x004E4942:
                    glb_bin = chunk
            self.doc = json.loads(js.decode('utf-8'))
        else:
            self.doc = json.loads(data.decode('utf-8'))
        self.bufs = []
        for buf in self.doc['buffers']:
            uri = buf.get('uri')
            if uri is None:
                raw = glb_bin
            elif uri.startswith('data:'):
                raw = base64.b64decode(uri.split(',', 1)[1])
            else:
                with open(os.path.join(os.path.dirname(path), uri), 'rb') as fh:
                    raw = fh.read()
            assert len(raw) >= buf['byteLength']
            self.bufs.append(raw)

    def _rows(self, view_i, byte_offset, ctype, n, count, stride=None):
        v = self.doc['bufferViews'][view_i]
        fmt = '<' + COMP_FMT[ctype] * n
        esz = struct.calcsize(fmt)
        stride = stride or v.get('byteStride', esz)
        base = v.get('byteOffset', 0) + byte_offset
        assert byte_offset + stride * (count - 1) + esz <= v['byteLength']
        raw = self.bufs[v['buffer']]
        return [struct.unpack_from(fmt, raw, base + i * stride) for i in range(count)]

    def read(self, ai):
        a = self.doc['accessors'][ai]
        n, ct = NCOMP[a['type']], a['componentType']
        if 'bufferView' in a:
            rows = self._rows(a['bufferView'], a.get('byteOffset', 0), ct, n, a['count'])
        else:
            rows = [(0,) * n] * a['count']
        sp = a.get('sparse')
        if sp:
            rows = list(rows)
            idx = self._rows(sp['indices']['bufferView'], sp['indices'].get('byteOffset', 0),
                             sp['indices']['componentType'], 1, sp['count'])
            val = self._rows(sp['values']['bufferView'], sp['values'].get('byteOffset', 0),
                             ct, n, sp['count'], stride=struct.calcsize('<' + COMP_FMT[ct] * n))
            for (i,), v in zip(idx, val):
                rows[i] = v
        if a.get('normalized'):
            div = {UBYTE: 255.0, USHORT: 65535.0}[ct]
            rows = [tuple(c / div for c in r) for r in rows]
        elif ct == FLOAT:
            rows = [tuple(float(c) for c in r) for r in rows]
        return [tuple(r) for r in rows]

    def triangles(self, prim):
        if 'indices' in prim:
            idx = [r[0] for r in self.read(prim['indices'])]
        else:
            idx = list(range(self.doc['accessors'][prim['attributes']['POSITION']]['count']))
        return [tuple(idx[i:i + 3]) for i in range(0, len(idx), 3)]


def sample(asset, sampler, t):
    """Evaluate an animation sampler at time t (values clamp outside the keys)."""
    ts = [r[0] for r in asset.read(sampler['input'])]
    flat = [c for r in asset.read(sampler['output']) for c in r]
    interp = sampler.get('interpolation', 'LINEAR')
    per = 3 if interp == 'CUBICSPLINE' else 1
    n = len(flat) // (len(ts) * per)

    def key(k, part=0):  # part: 0 in-tangent, 1 value, 2 out-tangent (cubic only)
        i = (k * per + (part if per == 3 else 0)) * n
        return tuple(flat[i:i + n])

    val = 1 if per == 3 else 0
    if t <= ts[0]:
        return key(0, val)
    if t >= ts[-1]:
        return key(len(ts) - 1, val)
    k = max(i for i in range(len(ts)) if ts[i] <= t)
    td = ts[k + 1] - ts[k]
    s = (t - ts[k]) / td
    if interp == 'STEP':
        return key(k)
    if interp == 'LINEAR':
        a, b = key(k), key(k + 1)
        if n == 4 and sampler.get('_path') == 'rotation':
            return quat_slerp(a, b, s)
        return tuple(x + (y - x) * s for x, y in zip(a, b))
    h00, h10 = 2 * s ** 3 - 3 * s ** 2 + 1, s ** 3 - 2 * s ** 2 + s
    h01, h11 = -2 * s ** 3 + 3 * s ** 2, s ** 3 - s ** 2
    v = tuple(h00 * vk + td * h10 * bk + h01 * vk1 + td * h11 * ak1
              for vk, bk, vk1, ak1 in zip(key(k, 1), key(k, 2), key(k + 1, 1), key(k + 1, 0)))
    return normalize(v) if sampler.get('_path') == 'rotation' else v


def pose_at(asset, anim_i, t):
    """{node: {path: value}} for animation anim_i at time t ({} = rest pose)."""
    pose = {}
    if anim_i is None:
        return pose
    anim = asset.doc['animations'][anim_i]
    for ch in anim['channels']:
        s = dict(anim['samplers'][ch['sampler']], _path=ch['target']['path'])
        pose.setdefault(ch['target']['node'], {})[ch['target']['path']] = sample(asset, s, t)
    return pose


def global_matrices(nodes, pose):
    parent = {c: i for i, n in enumerate(nodes) for c in n.get('children', [])}
    cache = {}

    def glob(i):
        if i not in cache:
            n, o = nodes[i], pose.get(i, {})
            if 'matrix' in n:
                local = mat_from_colmajor(n['matrix'])
            else:
                local = mat_trs(o.get('translation', n.get('translation', [0, 0, 0])),
                                o.get('rotation', n.get('rotation', [0, 0, 0, 1])),
                                o.get('scale', n.get('scale', [1, 1, 1])))
            cache[i] = mat_mul(glob(parent[i]), local) if i in parent else local
        return cache[i]

    return [glob(i) for i in range(len(nodes))]


def skinned(asset, node_i, pose, renormalize=False):
    """Reference LBS: per primitive, list of skinned positions (double).

    Morph targets are applied first (POSITION deltas with the animated, node or
    mesh default weights), then p' = sum_i w_i * (G[joint_i] * IBM[joint_i]) * p.
    The skinned node's own transform is ignored, as the glTF spec requires."""
    doc = asset.doc
    node = doc['nodes'][node_i]
    mesh = doc['meshes'][node['mesh']]
    skin = doc['skins'][node['skin']]
    G = global_matrices(doc['nodes'], pose)
    nj = len(skin['joints'])
    ibms = ([mat_from_colmajor(r) for r in asset.read(skin['inverseBindMatrices'])]
            if 'inverseBindMatrices' in skin else [mat_identity()] * nj)
    J = [mat_mul(G[j], ibms[k]) for k, j in enumerate(skin['joints'])]
    mw = pose.get(node_i, {}).get('weights', node.get('weights', mesh.get('weights')))
    out = []
    for prim in mesh['primitives']:
        at = prim['attributes']
        pos = asset.read(at['POSITION'])
        for k, tgt in enumerate(prim.get('targets', [])):
            if mw and mw[k] != 0 and 'POSITION' in tgt:
                pos = [add(p, scale(d, mw[k])) for p, d in zip(pos, asset.read(tgt['POSITION']))]
        infl = [[] for _ in pos]
        s = 0
        while 'JOINTS_%d' % s in at:
            for v, (js, ws) in enumerate(zip(asset.read(at['JOINTS_%d' % s]), asset.read(at['WEIGHTS_%d' % s]))):
                infl[v].extend(zip(js, ws))
            s += 1
        res = []
        for p, inf in zip(pos, infl):
            tot = sum(w for _, w in inf) if renormalize else 1.0
            q = (0.0, 0.0, 0.0)
            for j, w in inf:
                if w:
                    q = add(q, scale(mat_apply(J[j], p), w / tot))
            res.append(q)
        out.append(res)
    return out


def topology(positions, tris):
    """Weld exactly equal float32 positions; return components and edge stats."""
    weld, ids = {}, []
    for p in positions:
        ids.append(weld.setdefault(p, len(weld)))
    wt = [tuple(ids[i] for i in t) for t in tris]
    directed = {}
    for t in wt:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            directed[(a, b)] = directed.get((a, b), 0) + 1
    und = {}
    for (a, b), c in directed.items():
        k = (min(a, b), max(a, b))
        und[k] = und.get(k, 0) + c
    parent = list(range(len(weld)))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for t in wt:
        parent[find(t[1])] = find(t[0])
        parent[find(t[2])] = find(t[0])
    comps = {}
    for ti, t in enumerate(wt):
        comps.setdefault(find(t[0]), []).append(ti)
    wpos = list(weld)
    result = []
    for root, tlist in comps.items():
        verts = {v for ti in tlist for v in wt[ti]}
        edges = {(min(a, b), max(a, b)) for ti in tlist for a, b in
                 ((wt[ti][0], wt[ti][1]), (wt[ti][1], wt[ti][2]), (wt[ti][2], wt[ti][0]))}
        boundary = sum(1 for e in edges if und[e] == 1)
        nonmanifold = sum(1 for e in edges if und[e] > 2)
        consistent = all(directed.get((a, b), 0) <= 1 for ti in tlist for a, b in
                         ((wt[ti][0], wt[ti][1]), (wt[ti][1], wt[ti][2]), (wt[ti][2], wt[ti][0])))
        vol = sum(dot(wpos[wt[ti][0]], cross(wpos[wt[ti][1]], wpos[wt[ti][2]])) for ti in tlist) / 6.0
        result.append({'tris': len(tlist), 'verts': len(verts), 'edges': len(edges),
                       'boundary': boundary, 'nonmanifold': nonmanifold, 'consistent': consistent,
                       'closed': boundary == 0 and nonmanifold == 0 and consistent,
                       'volume': vol, 'first_tri': min(tlist)})
    result.sort(key=lambda c: c['first_tri'])
    return {'welded': len(weld), 'components': result}


def volume(positions, tris):
    return sum(dot(positions[a], cross(positions[b], positions[c])) for a, b, c in tris) / 6.0


def raw_components(tris):
    """Connected components by raw vertex index (i.e. before any welding)."""
    parent = {}

    def find(x):
        parent.setdefault(x, x)
        while parent[x] != x:
            x = parent[x]
        return x

    for t in tris:
        for v in t[1:]:
            a, b = find(t[0]), find(v)
            if a != b:
                parent[b] = a
    return len({find(t[0]) for t in tris})


def raw_boundary_edges(tris):
    und = {}
    for t in tris:
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            k = (min(a, b), max(a, b))
            und[k] = und.get(k, 0) + 1
    return sum(1 for c in und.values() if c == 1)


# ---------------------------------------------------------------------------
# Checks and README formatting helpers
# ---------------------------------------------------------------------------
def check(label, got, want, tol=2e-6):
    got, want = tuple(got), tuple(want)
    if len(got) != len(want) or any(abs(g - w) > tol for g, w in zip(got, want)):
        raise AssertionError('%s: got %r, expected %r' % (label, got, want))


def fnum(x):
    s = '%.6f' % x
    return '0.000000' if s == '-0.000000' else s


def fvec(v):
    return '(' + ', '.join(fnum(x) for x in v) + ')'


def fexact(v):
    """Short exact-ish form for values that are simple decimals."""
    return '[' + ', '.join(('%.9g' % x) for x in v) + ']'


def mat_rows(m):
    return '\n'.join('    [' + ', '.join('%10s' % fnum(m[r][c]) for c in range(4)) + ']' for r in range(4))


def topo_lines(asset, mesh_i=0):
    """README lines: per-primitive raw and welded topology of a mesh."""
    doc = asset.doc
    lines = []
    allpos, alltris = [], []
    for pi, prim in enumerate(doc['meshes'][mesh_i]['primitives']):
        pos = asset.read(prim['attributes']['POSITION'])
        tris = asset.triangles(prim)
        top = topology(pos, tris)
        lines.append('- primitive %d: %d vertices, %d triangles; before welding %d component(s), %d boundary edges; '
                     'after welding exactly-equal positions: %d vertices, %d component(s)'
                     % (pi, len(pos), len(tris), raw_components(tris), raw_boundary_edges(tris), top['welded'],
                        len(top['components'])))
        for c in top['components']:
            lines.append('  - %s: %d vertices, %d edges, %d triangles, %d boundary edges, Euler characteristic %d, '
                         'signed volume %s' % ('CLOSED' if c['closed'] else 'OPEN', c['verts'], c['edges'], c['tris'],
                                               c['boundary'], c['verts'] - c['edges'] + c['tris'],
                                               ('%.9f' % c['volume']) if c['closed'] else 'n/a (open)'))
        base = len(allpos)
        allpos += pos
        alltris += [tuple(base + i for i in t) for t in tris]
    return lines, topology(allpos, alltris)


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


# ---------------------------------------------------------------------------
# Geometry shared by several files
# ---------------------------------------------------------------------------
CYL_SEG, CYL_RINGS, CYL_R = 24, 41, 0.25


def cylinder():
    """Closed cylinder along +X, x in [0, 2], radius 0.25, 24 segments, 41 rings.

    Vertex layout (1075 vertices):
      side  k*25 + j  (k = ring 0..40, x = f32(k/20); j = 0..24, phi = 15 deg * j;
                       j = 24 copies the position/normal of j = 0 bit for bit, u = 1)
      cap0  1025 + j  (j = 0..23, copy of side ring 0 positions, normal -X), 1049 = centre (0,0,0)
      cap1  1050 + j  (j = 0..23, copy of side ring 40 positions, normal +X), 1074 = centre (2,0,0)
    position(k, j) = (x_k, 0.25 cos(phi_j), 0.25 sin(phi_j)); normal = (0, cos phi, sin phi)."""
    ring = [cos_sin_deg(15.0 * j) for j in range(CYL_SEG)]
    pos, nrm, uv, ring_of = [], [], [], []
    for k in range(CYL_RINGS):
        x = f32(k / 20.0)
        for j in range(CYL_SEG + 1):
            c, s = ring[j % CYL_SEG]
            pos.append((x, f32(CYL_R * c), f32(CYL_R * s)))
            nrm.append((0.0, f32(c), f32(s)))
            uv.append((f32(j / 24.0), f32(k / 40.0)))
            ring_of.append(k)
    tris = grid_tris(CYL_RINGS, CYL_SEG + 1)
    for k, nx in ((0, -1.0), (CYL_RINGS - 1, 1.0)):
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


def add_mesh(b, name, prims):
    return b.add('meshes', {'name': name, 'primitives': prims})


def skinned_attrs(b, pos, nrm, joints, weights, uv=None, joints_ctype=UBYTE, weights_ctype=FLOAT, buffer=0,
                  set_index=0):
    """Vertex attributes in a fixed order, one tightly packed buffer view each."""
    at = {}
    if pos is not None:
        at['POSITION'] = b.data(pos, FLOAT, 'VEC3', ARRAY_BUFFER, bounds=True, buffer=buffer)
    if nrm is not None:
        at['NORMAL'] = b.data(nrm, FLOAT, 'VEC3', ARRAY_BUFFER, buffer=buffer)
    if uv is not None:
        at['TEXCOORD_0'] = b.data(uv, FLOAT, 'VEC2', ARRAY_BUFFER, buffer=buffer)
    if joints is not None:
        at['JOINTS_%d' % set_index] = b.data(joints, joints_ctype, 'VEC4', ARRAY_BUFFER, buffer=buffer)
    if weights is not None:
        at['WEIGHTS_%d' % set_index] = b.data(weights, weights_ctype, 'VEC4', ARRAY_BUFFER,
                                              normalized=weights_ctype != FLOAT, buffer=buffer)
    return at


def add_channel_anim(b, name, channels, buffer=0):
    """channels: list of (node, path, times, values(list of tuples), interpolation)."""
    samplers, chans = [], []
    for node, path, ts, vals, interp in channels:
        inp = b.times(ts, buffer=buffer)
        atype = {'translation': 'VEC3', 'scale': 'VEC3', 'rotation': 'VEC4', 'weights': 'SCALAR'}[path]
        rows = [tuple(f32(c) for c in v) for v in vals] if path != 'weights' else [f32(c) for v in vals for c in v]
        out = b.data(rows, FLOAT, atype, buffer=buffer)
        chans.append({'sampler': len(samplers), 'target': {'node': node, 'path': path}})
        samplers.append({'input': inp, 'interpolation': interp, 'output': out})
    return b.add('animations', {'name': name, 'channels': chans, 'samplers': samplers})


def bind_ibms(b, joints):
    """Inverse bind matrices = inverse of each joint's rest global transform."""
    G = global_matrices(b.doc['nodes'], {})
    return [mat_inverse(G[j]) for j in joints]


def md_table(header, rows):
    out = ['| ' + ' | '.join(header) + ' |', '|' + '|'.join('---' for _ in header) + '|']
    out += ['| ' + ' | '.join(str(c) for c in r) + ' |' for r in rows]
    return out


def node_table(doc):
    rows = []
    for i, n in enumerate(doc['nodes']):
        props = []
        for k in ('translation', 'rotation', 'scale', 'matrix'):
            if k in n:
                props.append('%s %s' % (k, fexact(n[k])))
        if 'mesh' in n:
            props.append('mesh %d' % n['mesh'])
        if 'skin' in n:
            props.append('skin %d' % n['skin'])
        if 'children' in n:
            props.append('children %s' % n['children'])
        rows.append((i, '`%s`' % n.get('name', ''), '; '.join(props) or '-'))
    return md_table(('node', 'name', 'properties'), rows)


def skin_lines(doc):
    lines = []
    for si, s in enumerate(doc.get('skins', [])):
        names = ['%d=`%s`(node %d)' % (k, doc['nodes'][j]['name'], j) for k, j in enumerate(s['joints'])]
        lines.append('- skins[%d]: joints %s, joint order: %s%s' % (
            si, s['joints'], ', '.join(names),
            (', skeleton %d' % s['skeleton']) if 'skeleton' in s else ''))
    return lines


def anim_lines(asset):
    doc = asset.doc
    lines = []
    for ai, an in enumerate(doc.get('animations', [])):
        lines.append('- animations[%d] `%s`:' % (ai, an['name']))
        for ci, ch in enumerate(an['channels']):
            s = an['samplers'][ch['sampler']]
            ts = [r[0] for r in asset.read(s['input'])]
            vals = asset.read(s['output'])
            lines.append('  - channel %d: node %d `%s` .%s, sampler %d, %s, input accessor %d, output accessor %d' % (
                ci, ch['target']['node'], doc['nodes'][ch['target']['node']]['name'], ch['target']['path'],
                ch['sampler'], s['interpolation'], s['input'], s['output']))
            lines.append('    - times %s' % fexact(ts))
            if ch['target']['path'] == 'weights':
                n = len(vals) // len(ts)
                vals = [tuple(v[0] for v in vals[i:i + n]) for i in range(0, len(vals), n)]
            lines.append('    - values (float32) %s' % ', '.join(fexact(v) for v in vals))
    return lines


def accessor_uses(doc):
    """accessor index -> list of human-readable uses."""
    uses = {}
    for mi, m in enumerate(doc.get('meshes', [])):
        for pi, p in enumerate(m['primitives']):
            where = 'meshes[%d].primitives[%d]' % (mi, pi)
            for name, ai in p['attributes'].items():
                uses.setdefault(ai, []).append('%s %s' % (where, name))
            if 'indices' in p:
                uses.setdefault(p['indices'], []).append('%s indices' % where)
            for ti, t in enumerate(p.get('targets', [])):
                for name, ai in t.items():
                    uses.setdefault(ai, []).append('%s target %d %s' % (where, ti, name))
    for si, sk in enumerate(doc.get('skins', [])):
        if 'inverseBindMatrices' in sk:
            uses.setdefault(sk['inverseBindMatrices'], []).append('skins[%d] inverseBindMatrices' % si)
    for ai, an in enumerate(doc.get('animations', [])):
        for si, smp in enumerate(an['samplers']):
            uses.setdefault(smp['input'], []).append('animations[%d].samplers[%d] input' % (ai, si))
            uses.setdefault(smp['output'], []).append('animations[%d].samplers[%d] output' % (ai, si))
    return uses


def accessor_lines(doc):
    uses = accessor_uses(doc)
    rows = []
    for i, a in enumerate(doc['accessors']):
        rows.append((i, '; '.join(uses.get(i, ['(unused)'])), a['type'],
                     CTYPE_NAME[a['componentType']] + (' normalized' if a.get('normalized') else ''),
                     a['count'], a.get('bufferView', '(none)') if 'bufferView' in a else '(none)',
                     'yes' if 'sparse' in a else ''))
    return md_table(('accessor', 'used as', 'type', 'componentType', 'count', 'bufferView', 'sparse'), rows)


SECTIONS = []  # (title, markdown lines) in README order


def doc_section(title, lines):
    SECTIONS.append((title, lines))


# ---------------------------------------------------------------------------
# 1 + 2. elbow.gltf and twist.glb: the cylinder rig
# ---------------------------------------------------------------------------
def build_cylinder_rig(mesh_node_name, anim_name, axis, idx_ctype):
    """Cylinder mesh + 2-joint rig (upper at origin, lower at x = 1) + one
    LINEAR rotation animation of `lower` about `axis`, keys every 0.25 s."""
    b = Builder()
    pos, nrm, uv, ring_of, tris = cylinder()
    joints, weights = [], []
    for k in ring_of:
        wl = ring_w_lower(k)
        wu = 1.0 - wl
        # Zero-weight slots carry joint 0 (glTF-Validator ACCESSOR_JOINTS_USED_ZERO_WEIGHT).
        joints.append((0, 1 if wl > 0 else 0, 0, 0))
        weights.append((wu, wl, 0.0, 0.0))
    at = skinned_attrs(b, pos, nrm, joints, weights, uv=uv)
    idx = b.data([i for t in tris for i in t], idx_ctype, 'SCALAR', ELEMENT_ARRAY_BUFFER)
    add_mesh(b, 'cylinder', [{'attributes': at, 'indices': idx, 'mode': 4}])
    b.doc['nodes'] = [
        {'name': mesh_node_name, 'mesh': 0, 'skin': 0},
        {'name': 'upper', 'children': [2]},
        {'name': 'lower', 'translation': [1.0, 0.0, 0.0]},
    ]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    ibm = b.ibm(bind_ibms(b, [1, 2]))
    b.doc['skins'] = [{'name': 'rig', 'inverseBindMatrices': ibm, 'joints': [1, 2], 'skeleton': 1}]
    step = 30.0 if anim_name == 'bend' else 45.0
    ts = [0.0, 0.25, 0.5, 0.75, 1.0]
    add_channel_anim(b, anim_name, [(2, 'rotation', ts, [quat_axis_angle(axis, step * i) for i in range(5)], 'LINEAR')])
    return b, tris


def cylinder_doc(asset, idx_name, full=True):
    doc = asset.doc
    lines = [] if not full else [
        'Closed cylinder along +X, x in [0, 2], radius 0.25, 24 segments around, 41 rings '
        '(x_k = float32(k/20), k = 0..40), both ends closed by triangle fans.',
        '',
        'Vertex layout (1075 vertices, all positions float32, no negative zeros):',
        '',
        '- side: index `k*25 + j`, ring k = 0..40, segment j = 0..24, phi_j = 15 deg * j; '
        'position `(x_k, 0.25*cos(phi_j), 0.25*sin(phi_j))`, normal `(0, cos phi_j, sin phi_j)`, '
        'TEXCOORD_0 `(j/24, k/40)`. Segment 24 is the UV seam: its position and normal are bit-identical '
        'copies of segment 0 (u = 1 instead of 0). cos/sin are exact (0, +-1) at multiples of 90 deg, so '
        'e.g. j = 0 is `(x, 0.25, 0)` and j = 6 is `(x, 0, 0.25)`.',
        '- cap at x = 0: indices 1025..1048 are bit-identical copies of ring 0 positions (segments 0..23) '
        'with normal (-1,0,0); 1049 is the centre (0,0,0). Cap UV `(0.5+0.5cos phi, 0.5+0.5 sin phi)`, centre (0.5,0.5).',
        '- cap at x = 2: indices 1050..1073 copy ring 40, normal (+1,0,0); 1074 is the centre (2,0,0).',
        '- triangles: 1920 side triangles (two per quad, quads in ring-major order) then 24 + 24 fan '
        'triangles; 1968 triangles, indices %s (%d indices).' % (idx_name, 1968 * 3),
        '',
        'Weights (float WEIGHTS_0, JOINTS_0 unsigned byte): for ring k, `w_lower = smoothstep(x; 0.8, 1.2)` '
        '= 0 for k <= 16, 1 for k >= 24, `3t^2 - 2t^3` with `t = (k-16)/8` in between; `w_upper = 1 - w_lower`. '
        'These are exact dyadic numbers, so each vertex sums to exactly 1.0f. JOINTS_0 = `[0, 1, 0, 0]` where '
        'w_lower > 0 and `[0, 0, 0, 0]` where w_lower = 0 (zero-weight slots always name joint 0). '
        'WEIGHTS_0 = `[w_upper, w_lower, 0, 0]`. Caps use the weights of their ring (k = 0 or 40).',
        '',
    ]
    if full:
        lines += md_table(('ring k', 'x', 'w_upper', 'w_lower'), [(k, fnum(k / 20.0), repr(1 - ring_w_lower(k)),
                                                                   repr(ring_w_lower(k))) for k in range(16, 25)])
        lines += ['']
    lines += ['Nodes, skin, animation:', '']
    lines += node_table(doc)
    lines += [''] + skin_lines(doc)
    lines += ['- inverseBindMatrices (accessor %d): upper = identity, lower = translate(-1, 0, 0).'
              % doc['skins'][0]['inverseBindMatrices']]
    lines += anim_lines(asset)
    lines += ['- scene 0 nodes %s (mesh node and the root joint; the mesh node is a root with identity transform).'
              % doc['scenes'][0]['nodes'], '']
    lines += ['Accessors (one tightly packed bufferView each):', ''] + accessor_lines(doc)
    top_lines, _ = topo_lines(asset)
    lines += ['', 'Topology:', ''] + top_lines
    n, r, L = 24, 0.25, 2.0
    vrest = L * (n / 2.0) * r * r * math.sin(2 * math.pi / n)
    vdata = volume(asset.read(0), asset.triangles(doc['meshes'][0]['primitives'][0]))
    lines += ['', 'Rest volume (closed form, regular 24-gon prism): `V = L * (N/2) * r^2 * sin(2*pi/N)` '
              '= 2 * 12 * 0.0625 * sin(15 deg) = **%.9f** m^3; from the stored float32 positions (double '
              'accumulation) %.9f (a true cylinder would be pi*r^2*L = %.9f).' % (vrest, vdata, math.pi * r * r * L), '']
    return lines, vrest, vdata


def make_elbow():
    b, tris = build_cylinder_rig('elbow_mesh', 'bend', (0.0, 0.0, 1.0), USHORT)
    write_gltf(b, 'elbow.gltf', 'collapsing elbow, external buffer', bin_names=['elbow.bin'])
    a = Asset('elbow.gltf')
    lines, vrest, vdata = cylinder_doc(a, 'UNSIGNED_SHORT')
    pos = a.read(0)
    check('elbow rest volume', [volume(pos, tris)], [vrest], 1e-6)
    # Closed-form answers: lower rotates about the point (1,0,0) by theta about +Z;
    # p' = w_upper * p + w_lower * ((1,0,0) + Rz(theta) (p - (1,0,0))).
    def closed(p, wl, deg):
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        rel = (p[0] - 1, p[1], p[2])
        pl = (1 + c * rel[0] - s * rel[1], s * rel[0] + c * rel[1], rel[2])
        return tuple((1 - wl) * x + wl * y for x, y in zip(p, pl))

    verts = [(0, 'ring 0, seg 0'), (500, 'ring 20 (x=1), seg 0'), (506, 'ring 20, seg 6'),
             (512, 'ring 20, seg 12'), (450, 'ring 18 (x=0.9), seg 0'), (1000, 'ring 40 (x=2), seg 0'),
             (1006, 'ring 40, seg 6'), (1074, 'cap centre x=2')]
    times = [0.25, 0.375, 0.5, 0.75, 1.0]
    rows, vols, W = [], [], a.read(4)
    S = {t: skinned(a, 0, pose_at(a, 0, t))[0] for t in times}
    for t in times:
        vols.append((t, volume(S[t], tris)))
        for vi, _ in verts:
            check('elbow v%d t=%g' % (vi, t), S[t][vi], closed(pos[vi], W[vi][1], 120.0 * t), 2e-6)
    for vi, desc in verts:
        rows.append([vi, desc, fvec(pos[vi])] + [fvec(S[t][vi]) for t in times])
    P = skinned(a, 0, pose_at(a, 0, 0.75))[0]
    check('elbow tip', P[1000], (0.75, 1.0, 0.0))
    check('elbow mid collapse', P[500], (0.875, 0.125, 0.0))
    check('elbow cap centre', P[1074], (1.0, 1.0, 0.0))
    lines += ['Expected LBS positions (bend angle theta = 120 deg * t about +Z, slerp between keys gives exactly '
              'that angle; closed form `p\' = w_upper*p + w_lower*((1,0,0) + Rz(theta)(p - (1,0,0)))`). '
              'Hand-checkable at t = 0.75 (theta = 90 deg): vertex 1000 (2,0.25,0) -> (0.75, 1, 0); '
              'vertex 1074 (2,0,0) -> (1, 1, 0); vertex 500 (1,0.25,0), w = 0.5/0.5 -> (0.875, 0.125, 0) '
              '(the classic collapse: lower copy is (0.75, 0, 0)).', '']
    lines += md_table(['vertex', 'where', 'rest'] + ['t=%g' % t for t in times], rows)
    lines += ['', 'Reference LBS signed volume of the closed mesh (double-precision skinning and accumulation from the '
              'float32 data, tolerance ~1e-6; volume correction should bring these back to the rest volume %.9f):'
              % vdata, '']
    lines += md_table(('t', 'theta', 'V_lbs', 'V_lbs / V_rest'),
                      [('%g' % t, '%g deg' % (120 * t), '%.9f' % v, '%.6f' % (v / vdata)) for t, v in [(0.0, vdata)] + vols])
    doc_section('elbow.gltf + elbow.bin', lines)
    return a


def make_twist():
    b, tris = build_cylinder_rig('twist_mesh', 'twist', (1.0, 0.0, 0.0), UINT)
    write_bytes('twist.glb', glb_bytes(b), 'candy-wrapper twist, binary glTF')
    a = Asset('twist.glb')
    lines, vrest, vdata = cylinder_doc(a, 'UNSIGNED_INT (5125)', full=False)
    lines[0:0] = ['Binary glTF (GLB v2: JSON chunk padded with spaces, one BIN chunk, buffer 0 has no uri). '
                  'Same cylinder (identical POSITION/NORMAL/TEXCOORD_0/JOINTS_0/WEIGHTS_0 data and vertex '
                  'numbering -- see elbow.gltf), same nodes except that the mesh node is named `twist_mesh`, '
                  'same skin; only the index type (**UNSIGNED_INT**, 5904 indices) and the animation differ.', '']
    pos = a.read(0)

    def closed(p, wl, deg):
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        pl = (p[0], c * p[1] - s * p[2], s * p[1] + c * p[2])
        return tuple((1 - wl) * x + wl * y for x, y in zip(p, pl))

    verts = [(500, 'ring 20 (x=1), seg 0'), (506, 'ring 20, seg 6'), (450, 'ring 18 (x=0.9), seg 0'),
             (550, 'ring 22 (x=1.1), seg 0'), (1000, 'ring 40 (x=2), seg 0'), (1006, 'ring 40, seg 6')]
    times = [0.25, 0.5, 0.75, 1.0]
    rows, vols, W = [], [], a.read(4)
    S = {t: skinned(a, 0, pose_at(a, 0, t))[0] for t in times}
    for t in times:
        vols.append((t, volume(S[t], tris)))
        for vi, _ in verts:
            check('twist v%d' % vi, S[t][vi], closed(pos[vi], W[vi][1], 180.0 * t))
    for vi, desc in verts:
        rows.append([vi, desc, fvec(pos[vi])] + [fvec(S[t][vi]) for t in times])
    P = skinned(a, 0, pose_at(a, 0, 1.0))[0]
    check('twist full collapse', P[500], (1.0, 0.0, 0.0))
    check('twist tip', P[1000], (2.0, -0.25, 0.0))
    lines += ['Expected LBS positions (twist angle theta = 180 deg * t about +X through the axis; closed form '
              '`p\' = w_upper*p + w_lower*Rx(theta)p` since the lower joint lies on the X axis). '
              'At t = 1 (180 deg) every vertex of ring 20 (w = 0.5/0.5) collapses onto the axis point (1, 0, 0) '
              '(candy wrapper); vertex 1000 (2, 0.25, 0) -> (2, -0.25, 0). At t = 0.5 (90 deg) ring 20 has radius '
              '0.25/sqrt(2) = 0.176777.', '']
    lines += md_table(['vertex', 'where', 'rest'] + ['t=%g' % t for t in times], rows)
    lines += ['', 'Reference LBS signed volume (double-precision skinning and accumulation from the float32 data; '
              'rest %.9f):' % vdata, '']
    lines += md_table(('t', 'theta', 'V_lbs', 'V_lbs / V_rest'),
                      [('%g' % t, '%g deg' % (180 * t), '%.9f' % v, '%.6f' % (v / vdata)) for t, v in [(0.0, vdata)] + vols])
    doc_section('twist.glb', lines)
    return a


# ---------------------------------------------------------------------------
# 3. creature.gltf: three primitives (2 closed, 1 open), ubyte weights, data URIs
# ---------------------------------------------------------------------------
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


def make_creature():
    b = Builder(nbuffers=2)  # buffer 0: geometry, buffer 1: inverse bind matrices + animation
    prims = []
    # (a) body: closed UV sphere 16 x 12, hips/spine blend by height.
    bpos, bnrm, buv, by, btris = uv_sphere((0.0, 1.25, 0.0), 0.5, 16, 12)
    bj, bw = [], []
    for y in by:
        j, w = two_joint_bytes(0, 1, smoothstep(1.1, 1.5, y))
        bj.append(j)
        bw.append(w)
    at = skinned_attrs(b, bpos, bnrm, bj, bw, uv=buv, weights_ctype=UBYTE)
    prims.append({'attributes': at, 'indices': b.data([i for t in btris for i in t], USHORT, 'SCALAR',
                                                      ELEMENT_ARRAY_BUFFER), 'mode': 4, 'extras': {'name': 'body'}})
    # (b) eye: closed UV sphere 8 x 6, 100% spine, UNSIGNED_BYTE indices.
    epos, enrm, euv, _, etris = uv_sphere((0.2, 1.6, 0.42), 0.08, 8, 6)
    at = skinned_attrs(b, epos, enrm, [(1, 0, 0, 0)] * len(epos), [(255, 0, 0, 0)] * len(epos), uv=euv,
                       weights_ctype=UBYTE)
    prims.append({'attributes': at, 'indices': b.data([i for t in etris for i in t], UBYTE, 'SCALAR',
                                                      ELEMENT_ARRAY_BUFFER), 'mode': 4, 'extras': {'name': 'eye'}})
    # (c) tail: open tube along -Z, 8 segments (+ seam column), 5 rings, hips/tail blend by ring.
    tpos, tnrm, tuv, tj, tw = [], [], [], [], []
    for k in range(5):
        z = f32(-0.4 - 0.15 * k)
        jj, ww = two_joint_bytes(0, 2, k / 4.0)
        for j in range(9):
            c, s_ = cos_sin_deg(45.0 * (j % 8))
            tpos.append((f32(0.1 * c), f32(1.0 + 0.1 * s_), z))
            tnrm.append((f32(c), f32(s_), 0.0))
            tuv.append((f32(j / 8.0), f32(k / 4.0)))
            tj.append(jj)
            tw.append(ww)
    ttris = orient_outward(grid_tris(5, 9), tpos, tnrm)
    at = skinned_attrs(b, tpos, tnrm, tj, tw, uv=tuv, weights_ctype=UBYTE)
    prims.append({'attributes': at, 'indices': b.data([i for t in ttris for i in t], USHORT, 'SCALAR',
                                                      ELEMENT_ARRAY_BUFFER), 'mode': 4, 'extras': {'name': 'tail'}})
    add_mesh(b, 'creature', prims)
    b.doc['nodes'] = [
        {'name': 'creature', 'mesh': 0, 'skin': 0},
        {'name': 'hips', 'translation': [0.0, 1.0, 0.0], 'children': [2, 3]},
        {'name': 'spine', 'translation': [0.0, 0.5, 0.0]},
        {'name': 'tail', 'translation': [0.0, 0.0, -0.5]},
    ]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    ibm = b.ibm(bind_ibms(b, [1, 2, 3]), buffer=1)
    b.doc['skins'] = [{'name': 'creature_rig', 'inverseBindMatrices': ibm, 'joints': [1, 2, 3], 'skeleton': 1}]
    ts = [0.25 * i for i in range(9)]
    spine = [quat_axis_angle((0.0, 0.0, 1.0), 20.0 * (1 - abs(t - 1.0))) for t in ts]
    tail = [quat_axis_angle((0.0, 1.0, 0.0), -30.0 + 30.0 * t) for t in ts]
    add_channel_anim(b, 'wag', [(2, 'rotation', ts, spine, 'LINEAR'), (3, 'rotation', ts, tail, 'LINEAR')], buffer=1)
    write_gltf(b, 'creature.gltf', 'creature: 2 closed + 1 open primitive, data URIs')

    a = Asset('creature.gltf')
    doc = a.doc
    top_lines, whole = topo_lines(a)
    comps = whole['components']
    assert len(comps) == 3 and [c['closed'] for c in comps] == [True, True, False], comps
    assert comps[2]['boundary'] == 16
    vbody, veye = frustum_stack_volume(0.5, 16, 12), frustum_stack_volume(0.08, 8, 6)
    check('body volume', [comps[0]['volume']], [vbody], 1e-6)
    check('eye volume', [comps[1]['volume']], [veye], 1e-7)
    for pi in range(3):
        w = a.read(doc['meshes'][0]['primitives'][pi]['attributes']['WEIGHTS_0'])
        assert all(abs(sum(r) - 1.0) < 1e-12 for r in w)
    lines = [
        'All buffers are base64 `data:application/octet-stream;base64,` URIs: buffer 0 holds the geometry, '
        'buffer 1 the inverse bind matrices and the animation. One mesh `creature` with three primitives '
        '(primitive `extras.name` gives the part name). No materials.',
        '',
        '- primitive 0 `body`: closed UV sphere, centre (0, 1.25, 0), radius 0.5, 16 segments x 12 stacks. '
        'Vertex `i*17 + j` (row i = 0..12, theta_i = 15 deg * i from +Y; column j = 0..16, phi_j = 22.5 deg * j) '
        'at `c + r*(sin theta cos phi, cos theta, -sin theta sin phi)`; column 16 is a bit-identical copy of '
        'column 0 (UV seam, u = 1), rows 0 and 12 are 17 bit-identical copies of the pole (0, 1.75, 0) / '
        '(0, 0.75, 0). 221 vertices, 352 triangles (pole rows use one triangle per segment), indices UNSIGNED_SHORT.',
        '- primitive 1 `eye`: closed UV sphere, centre (0.2, 1.6, 0.42), radius 0.08, 8 segments x 6 stacks, '
        'same layout (vertex `i*9 + j`), 63 vertices, 80 triangles, indices **UNSIGNED_BYTE**. 100% spine.',
        '- primitive 2 `tail`: OPEN tube (no caps), axis x = 0, y = 1, from z = -0.4 to z = -1.0, radius 0.1, '
        '8 segments + seam column, 5 rings: vertex `k*9 + j` at `(0.1 cos phi_j, 1 + 0.1 sin phi_j, '
        'float32(-0.4 - 0.15k))`, phi_j = 45 deg * j, normal (cos phi, sin phi, 0). 45 vertices, 64 triangles, '
        'indices UNSIGNED_SHORT.',
        '',
        'Skin weights: JOINTS_0 UNSIGNED_BYTE, WEIGHTS_0 UNSIGNED_BYTE **normalized** (componentType 5121, '
        'normalized true), each vertex\'s four bytes sum to exactly 255; unused slots are (joint 0, weight 0); a '
        'vertex with a single influence is stored as joints [J,0,0,0], weights [255,0,0,0]. '
        'Byte rule: `b = floor(255*w + 0.5)`, other joint gets `255 - b`.',
        '',
        '- body: w_spine = smoothstep(y_nominal; 1.1, 1.5) of the row\'s nominal double height '
        'y = 1.25 + 0.5 cos(theta_i); joints [hips=0, spine=1]:',
        '',
    ]
    rows = []
    bjs = a.read(doc['meshes'][0]['primitives'][0]['attributes']['JOINTS_0'])
    bws = a.read(doc['meshes'][0]['primitives'][0]['attributes']['WEIGHTS_0'])
    for i in range(13):
        j0, w0 = bjs[i * 17], bws[i * 17]
        rows.append((i, fnum(1.25 + 0.5 * cos_sin_deg(15.0 * i)[0]), list(j0), [int(round(x * 255)) for x in w0]))
    lines += md_table(('row i', 'y nominal', 'JOINTS_0', 'WEIGHTS_0 bytes'), rows)
    lines += ['', '- eye: JOINTS_0 [1,0,0,0], WEIGHTS_0 [255,0,0,0] (100% spine).',
              '- tail: ring k has w_tail = k/4 -> bytes (hips, tail) = (255,0), (191,64), (127,128), (64,191), '
              '(0,255); JOINTS_0 [0,2,0,0] for the blended rings, [0,0,0,0] for ring 0 (weights [255,0,0,0]) and '
              '[2,0,0,0] for ring 4 (weights [255,0,0,0]).', '', 'Nodes, skin, animation:', '']
    lines += node_table(doc) + [''] + skin_lines(doc)
    lines += ['- inverseBindMatrices (accessor %d, buffer 1): translate(0,-1,0), translate(0,-1.5,0), '
              'translate(0,-1,0.5) (inverse rest globals: hips (0,1,0), spine (0,1.5,0), tail (0,1,-0.5)).'
              % doc['skins'][0]['inverseBindMatrices']]
    lines += anim_lines(a)
    lines += ['  - spine angle about +Z = 20 deg * (1 - |t - 1|) (0, 5, 10, 15, 20, 15, 10, 5, 0 deg at the keys); '
              'tail angle about +Y = -30 deg + 30 deg * t (-30 .. 30 in 7.5 deg steps). Between keys slerp gives '
              'exactly these piecewise-linear angles.', '']
    lines += ['Accessors:', ''] + accessor_lines(doc)
    lines += ['', 'Topology (per primitive, then the whole mesh welded across primitives -- the result is the same '
              'because no position is shared between parts):', ''] + top_lines
    lines += ['- whole mesh after welding: %d vertices, **3 components: body CLOSED, eye CLOSED, tail OPEN** '
              '(16 boundary edges = two open rings of 8).' % whole['welded'], '']
    lines += ['Rest volumes (closed form: a UV sphere polyhedron is a stack of regular N-gon frusta, '
              '`V = sum_i (y_i - y_{i+1})/3 * (N/2) sin(2pi/N) * (rho_i^2 + rho_i rho_{i+1} + rho_{i+1}^2)` with '
              '`y_i = r cos theta_i`, `rho_i = r sin theta_i`):', '',
              '- body: **%.9f** m^3 closed form, %.9f from the float32 data (sphere 4/3 pi r^3 = %.9f)'
              % (vbody, comps[0]['volume'], 4 / 3.0 * math.pi * 0.125),
              '- eye: **%.9f** m^3 closed form, %.9f from the float32 data' % (veye, comps[1]['volume']),
              '- tail: open, no volume.', '']
    # Closed-form skinned positions.
    def rot_about(p, c, axis, deg):
        q = quat_axis_angle(axis, deg)
        return add(c, mat_apply(mat_quat(q), sub(p, c)))

    P1 = skinned(a, 0, pose_at(a, 0, 1.0))
    P2 = skinned(a, 0, pose_at(a, 0, 2.0))
    P05 = skinned(a, 0, pose_at(a, 0, 0.5))
    eye = a.read(doc['meshes'][0]['primitives'][1]['attributes']['POSITION'])
    tailp = a.read(doc['meshes'][0]['primitives'][2]['attributes']['POSITION'])
    body = a.read(doc['meshes'][0]['primitives'][0]['attributes']['POSITION'])
    check('eye top t=1', P1[1][0], rot_about(eye[0], (0, 1.5, 0), (0, 0, 1), 20.0))
    check('tail tip t=2', P2[2][36], rot_about(tailp[36], (0, 1.0, -0.5), (0, 1, 0), 30.0))
    check('tail tip t=1', P1[2][36], tailp[36])
    check('body top t=1', P1[0][0], rot_about(body[0], (0, 1.5, 0), (0, 0, 1), 20.0))
    check('body bottom t=1', P1[0][12 * 17], body[12 * 17])
    check('tail mid t=0.5', P05[2][18], tuple(
        (127 * x + 128 * y) / 255.0 for x, y in zip(tailp[18], rot_about(tailp[18], (0, 1.0, -0.5), (0, 1, 0), -15.0))))
    sel = [(0, 0, 'body north pole (0,1.75,0), 100% spine'), (0, 8 * 17, 'body row 8 (y=1.0), 100% hips'),
           (0, 5 * 17, 'body row 5, blended'), (1, 0, 'eye north pole'), (1, 3 * 9 + 2, 'eye row 3, col 2'),
           (2, 0, 'tail ring 0 seg 0, 100% hips'), (2, 18, 'tail ring 2 seg 0 (127/128)'),
           (2, 36, 'tail ring 4 seg 0, 100% tail'), (2, 38, 'tail ring 4 seg 2')]
    times = [0.0, 0.5, 1.0, 2.0]
    poses = {t: skinned(a, 0, pose_at(a, 0, t)) for t in times}
    rows = []
    for pi, vi, desc in sel:
        rest = a.read(doc['meshes'][0]['primitives'][pi]['attributes']['POSITION'])[vi]
        rows.append(['%d / %d' % (pi, vi), desc, fvec(rest)] + [fvec(poses[t][pi][vi]) for t in times])
    lines += ['Expected LBS positions (primitive / vertex). Closed forms: 100%-spine vertices rotate about '
              '(0, 1.5, 0) around +Z by the spine angle; 100%-tail vertices rotate about (0, 1, -0.5) around +Y '
              'by the tail angle; 100%-hips vertices never move (hips is not animated). At t = 1 the tail angle '
              'is 0 (tail at rest) and the spine angle 20 deg; at t = 0 and t = 2 the spine angle is 0 '
              '(body and eye at rest) and the tail angle is -30 / +30 deg. Normalized-byte weights decode as b/255.', '']
    lines += md_table(['prim / vertex', 'where', 'rest'] + ['t=%g' % t for t in times], rows)
    vb = volume(P1[0], a.triangles(doc['meshes'][0]['primitives'][0]))
    lines += ['', 'Reference LBS volume of the body at t = 1: %.9f (rest from the float32 data %.9f, ratio %.6f); the '
              'eye is rigid (100%% spine), so its volume stays %.9f at every time.'
              % (vb, comps[0]['volume'], vb / comps[0]['volume'], comps[1]['volume']), '']
    doc_section('creature.gltf', lines)


# ---------------------------------------------------------------------------
# 4. features/: one small file per loader feature
# ---------------------------------------------------------------------------
def cube_doc_lines():
    lines = ['Unit cube used by most feature files: vertex i = `(i & 1, (i >> 1) & 1, (i >> 2) & 1)`, i.e.', '']
    lines += md_table(('i', 'position', 'NORMAL (corner normal (2p-1)/sqrt 3)'),
                      [(i, fexact(p), fvec(n)) for i, (p, n) in enumerate(zip(CUBE_POS, CUBE_NRM))])
    lines += ['', '12 triangles (CCW seen from outside), index list: `%s`. After welding: 8 vertices, 18 edges, '
              '1 CLOSED component, Euler characteristic 2, signed volume exactly 1.0.' % CUBE_IDX, '',
              'Unless a file says otherwise: node 0 is the skinned mesh node `cube` (root, identity transform, '
              'mesh 0, skin 0), node 1 is joint `j` (root, at the origin), skins[0].joints = [1], '
              'inverse bind matrix identity, every vertex JOINTS_0 = [0,0,0,0] (UNSIGNED_BYTE), WEIGHTS_0 = '
              '[1,0,0,0] (FLOAT), scene 0 nodes [0, 1]. With a single joint at the origin and identity IBM the '
              'skinned position is simply `joint_global * p`.', '']
    return lines


def cube_builder(joint_node_extra=None, weights=None, joints=None, with_uv=False):
    """Skinned unit cube + one joint `j`; returns the builder (nodes/skin set)."""
    b = Builder()
    n = len(CUBE_POS)
    at = skinned_attrs(b, CUBE_POS, CUBE_NRM, joints or [(0, 0, 0, 0)] * n, weights or [(1.0, 0.0, 0.0, 0.0)] * n)
    idx = b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER)
    add_mesh(b, 'cube', [{'attributes': at, 'indices': idx, 'mode': 4}])
    j = {'name': 'j'}
    if joint_node_extra:
        j.update(joint_node_extra)
    b.doc['nodes'] = [{'name': 'cube', 'mesh': 0, 'skin': 0}, j]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm(bind_ibms(b, [1])), 'joints': [1]}]
    return b


def feature_common(a, extra_lines=()):
    lines = list(extra_lines)
    lines += node_table(a.doc) + [''] + skin_lines(a.doc) + anim_lines(a)
    lines += ['', 'Accessors:', ''] + accessor_lines(a.doc) + ['']
    return lines


INTERP_T = [1.0, 2.0, 4.0]
INTERP_V = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 2.0, 0.0)]
CUBIC_IN = [(0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 3.0)]
CUBIC_OUT = [(2.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)]


def make_interp():
    expected = {
        'STEP': {0.5: (0, 0, 0), 1.0: (0, 0, 0), 1.5: (0, 0, 0), 2.0: (1, 0, 0), 3.0: (1, 0, 0), 4.0: (1, 2, 0),
                 5.0: (1, 2, 0)},
        'LINEAR': {0.5: (0, 0, 0), 1.0: (0, 0, 0), 1.5: (0.5, 0, 0), 2.0: (1, 0, 0), 3.0: (1, 1, 0),
                   4.0: (1, 2, 0), 5.0: (1, 2, 0)},
        'CUBICSPLINE': {0.5: (0, 0, 0), 1.0: (0, 0, 0), 1.5: (0.75, -0.125, 0), 2.0: (1, 0, 0), 2.5: (1, 0.3125, 0),
                        3.0: (1, 1, -0.5), 4.0: (1, 2, 0), 5.0: (1, 2, 0)},
    }
    for fname, interp in (('interp_step', 'STEP'), ('interp_linear', 'LINEAR'), ('interp_cubic', 'CUBICSPLINE')):
        b = cube_builder()
        if interp == 'CUBICSPLINE':
            vals = [v for k in range(3) for v in (CUBIC_IN[k], INTERP_V[k], CUBIC_OUT[k])]
        else:
            vals = INTERP_V
        add_channel_anim(b, 'move', [(1, 'translation', INTERP_T, vals, interp)])
        write_gltf(b, 'features/%s.gltf' % fname, '%s translation of a cube' % interp)
        a = Asset('features/%s.gltf' % fname)
        rows = []
        for t, want in sorted(expected[interp].items()):
            got = pose_at(a, 0, t)[1]['translation']
            check('%s t=%g' % (fname, t), got, want, 1e-12)
            P = skinned(a, 0, pose_at(a, 0, t))[0]
            check('%s skin' % fname, P[7], add((1, 1, 1), want), 1e-12)
            rows.append(('%g' % t, fexact(got), fexact(P[0]), fexact(P[7])))
        lines = ['Cube (see the cube table above) skinned 100%% to joint `j`; animation `move` translates `j` with a '
                 '%s sampler. Keys at t = 1, 2, 4 s (the clip starts after t = 0; before the first key the value '
                 'clamps to the first key, after the last key to the last key), values [0,0,0], [1,0,0], [1,2,0].'
                 % interp, '']
        if interp == 'CUBICSPLINE':
            lines += ['CUBICSPLINE output (accessor of 9 VEC3) stores per key (in-tangent a_k, value v_k, '
                      'out-tangent b_k): a = %s, v = %s, b = %s. '
                      '(a_0 and b_2 are unused by the spec formula.)' % (CUBIC_IN, INTERP_V, CUBIC_OUT), '',
                      'Spec formula: `p(t) = (2s^3-3s^2+1) v_k + td (s^3-2s^2+s) b_k + (-2s^3+3s^2) v_k+1 + '
                      'td (s^3-s^2) a_k+1`, td = t_k+1 - t_k, s = (t - t_k)/td. Hand computation:', '',
                      '- t = 1.5: k = 0, td = 1, s = 0.5, basis (h00, h10, h01, h11) = (0.5, 0.125, 0.5, -0.125): '
                      'p = 0.5*[0,0,0] + 0.125*[2,0,0] + 0.5*[1,0,0] - 0.125*[0,1,0] = **[0.75, -0.125, 0]**',
                      '- t = 3.0: k = 1, td = 2, s = 0.5: p = 0.5*[1,0,0] + 2*0.125*[0,0,1] + 0.5*[1,2,0] '
                      '+ 2*(-0.125)*[0,0,3] = **[1, 1, -0.5]**',
                      '- t = 2.5: k = 1, td = 2, s = 0.25, basis (0.84375, 0.140625, 0.15625, -0.046875): '
                      'p = **[1, 0.3125, 0]**', '']
        else:
            lines += ['Hand values: STEP holds the previous key (t = 1.5 -> [0,0,0], t = 3.0 -> [1,0,0]); LINEAR '
                      'interpolates (t = 1.5 -> [0.5,0,0], t = 3.0 -> [1,1,0]). For comparison, CUBICSPLINE in '
                      'interp_cubic.gltf gives [0.75,-0.125,0] and [1,1,-0.5].', '']
        lines += ['Expected joint translation and skinned positions (vertex 0 rest (0,0,0), vertex 7 rest (1,1,1); '
                  'every vertex moves by the translation):', '']
        lines += md_table(('t', 'translation of j', 'vertex 0', 'vertex 7'), rows) + ['']
        lines += feature_common(a)
        doc_section('features/%s.gltf' % fname, lines)


def make_slerp():
    b = cube_builder()
    q0 = (0.0, 0.0, 0.0, 1.0)
    q1 = quat_axis_angle((0.0, 1.0, 0.0), 90.0)
    q2 = quat_axis_angle((0.0, 1.0, 0.0), 300.0)  # = (0, 0.5, 0, -0.866): dot(q1, q2) < 0
    add_channel_anim(b, 'spin', [(1, 'rotation', [0.0, 1.0, 2.0], [q0, q1, q2], 'LINEAR')])
    write_gltf(b, 'features/interp_slerp.gltf', 'rotation slerp incl. shortest path')
    a = Asset('features/interp_slerp.gltf')
    rows = []
    want = {0.0: 0.0, 0.5: 45.0, 1.0: 90.0, 1.5: 15.0, 2.0: -60.0}
    for t, deg in sorted(want.items()):
        q = pose_at(a, 0, t)[1]['rotation']
        qe = quat_axis_angle((0, 1, 0), deg)
        if dot(q, qe) < 0:
            qe = tuple(-x for x in qe)
        check('slerp t=%g' % t, q, qe, 1e-6)
        P = skinned(a, 0, pose_at(a, 0, t))[0]
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        check('slerp v1', P[1], (c, 0, -s), 1e-6)
        rows.append(('%g' % t, '%g deg about +Y' % deg, fvec(q), fvec(P[1]), fvec(P[7])))
    d = dot(a.read(a.doc['animations'][0]['samplers'][0]['output'])[1], a.read(a.doc['animations'][0]['samplers'][0]['output'])[2])
    lines = ['Cube skinned 100%% to joint `j`; animation `spin` rotates `j` (LINEAR = slerp) with keys t = 0 -> '
             'identity [0,0,0,1], t = 1 -> 90 deg about +Y [0, 0.7071068, 0, 0.7071068], t = 2 -> the quaternion '
             'of 300 deg about +Y, [0, 0.5, 0, -0.8660254] (the same rotation as -60 deg). dot(key1, key2) = %.7f '
             '< 0, so the glTF shortest-path slerp (Appendix C: negate the second quaternion when the dot is '
             'negative) must be used. (270 deg was not used because its quaternion has dot exactly 0 with the 90 deg key, '
             'which makes "shortest path" ambiguous.)' % d, '',
             '- t = 0.5: 45 deg about +Y, q = [0, 0.3826834, 0, 0.9238795]; vertex 1 (1,0,0) -> (0.707107, 0, -0.707107).',
             '- t = 1.5: shortest path from +90 deg to -60 deg, halfway = **+15 deg about +Y**, q = +-[0, 0.1305262, 0, '
             '0.9914449]; vertex 1 -> (cos 15, 0, -sin 15) = (0.965926, 0, -0.258819). A naive slerp without the sign '
             'flip would give 195 deg about +Y (vertex 1 -> (-0.965926, 0, 0.258819)) -- a test should assert the former.',
             '- Rotation about +Y maps (x, y, z) -> (x cos a + z sin a, y, -x sin a + z cos a).', '']
    lines += md_table(('t', 'expected rotation', 'quaternion', 'vertex 1 (1,0,0)', 'vertex 7 (1,1,1)'), rows) + ['']
    lines += feature_common(a)
    doc_section('features/interp_slerp.gltf', lines)


def make_hierarchy():
    b = Builder()
    joints = [(1, 0, 0, 0), (1, 0, 0, 0), (0, 0, 0, 0), (0, 0, 0, 0)]  # skin joint 1 = a, joint 0 = b
    at = skinned_attrs(b, TETRA_POS, TETRA_NRM, joints, [(1.0, 0.0, 0.0, 0.0)] * 4)
    idx = b.data(TETRA_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER)
    add_mesh(b, 'tetra', [{'attributes': at, 'indices': idx, 'mode': 4}])
    rz90 = quat_axis_angle((0.0, 0.0, 1.0), 90.0)
    a_matrix = mat_mul(mat_translate((0, 1, 0)), mat_quat(quat_axis_angle((1.0, 0.0, 0.0), 90.0)))
    b.doc['nodes'] = [
        {'name': 'world', 'translation': [1.0, 2.0, 3.0], 'rotation': list(rz90), 'scale': [2.0, 2.0, 2.0],
         'children': [1]},
        {'name': 'a', 'matrix': mat_colmajor(a_matrix), 'children': [2]},
        {'name': 'b', 'translation': [0.5, 0.0, 0.0], 'rotation': [0.0, 0.0, 0.0, 1.0], 'scale': [1.0, 2.0, 1.0]},
        {'name': 'tetra', 'mesh': 0, 'skin': 0, 'translation': [100.0, 0.0, 0.0]},
    ]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 3]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm(bind_ibms(b, [2, 1])), 'joints': [2, 1],
                       'skeleton': 1}]
    add_channel_anim(b, 'move', [
        (0, 'translation', [0.0, 1.0], [(1.0, 2.0, 3.0), (1.0, 2.0, 5.0)], 'LINEAR'),
        (2, 'rotation', [0.0, 1.0], [(0.0, 0.0, 0.0, 1.0), quat_axis_angle((0.0, 1.0, 0.0), 90.0)], 'LINEAR'),
    ])
    write_gltf(b, 'features/hierarchy.gltf', 'non-joint animated parent, matrix joint, ignored mesh transform')
    a = Asset('features/hierarchy.gltf')
    Gb = global_matrices(a.doc['nodes'], {})
    G1 = global_matrices(a.doc['nodes'], pose_at(a, 0, 1.0))
    check('a bind pos', mat_apply(Gb[1], (0, 0, 0)), (-1, 2, 3), 1e-12)
    check('b bind pos', mat_apply(Gb[2], (0, 0, 0)), (-1, 3, 3), 1e-12)
    bind = skinned(a, 3, {})[0]
    for v in range(4):
        check('hier bind v%d' % v, bind[v], TETRA_POS[v], 1e-6)
    P1 = skinned(a, 3, pose_at(a, 0, 1.0))[0]
    for v, want in enumerate([(0, 0, 2), (1, 0, 2), (1, 4, 2), (2, 4, 3)]):
        check('hier t=1 v%d' % v, P1[v], want, 1e-6)
    P05 = skinned(a, 3, pose_at(a, 0, 0.5))[0]
    lines = [
        'Tests parent chains through a non-joint node, a joint given by `matrix`, TRS joints with non-uniform '
        'scale, a skin whose joint order differs from node order, and a skinned mesh node whose own transform '
        'must be IGNORED (glTF: only the joint globals and IBMs place a skinned mesh).', '',
        '- node 0 `world` (not a joint, scene root): translation [1,2,3], rotation 90 deg about +Z '
        '[0,0,0.7071068,0.7071068], scale [2,2,2]; child node 1.',
        '- node 1 `a` (joint): `matrix` = translate(0,1,0) * rotateX(90 deg), column-major `%s`; child node 2.'
        % fexact(a.doc['nodes'][1]['matrix']),
        '- node 2 `b` (joint): translation [0.5,0,0], rotation identity, scale [1,2,1].',
        '- node 3 `tetra` (root): mesh 0, skin 0, translation **[100,0,0] which must be ignored** '
        '(glTF-Validator reports warning NODE_SKINNED_MESH_LOCAL_TRANSFORMS for exactly this).',
        '- skins[0].joints = **[2, 1]**: skin joint 0 = `b`, skin joint 1 = `a`; skeleton = 1. IBMs are the '
        'inverses of the rest globals below.',
        '- tetrahedron vertices (world = mesh positions in bind pose): v0 (0,0,0), v1 (1,0,0) -> 100%% `a` '
        '(JOINTS_0 [1,0,0,0]); v2 (0,1,0), v3 (0,0,1) -> 100%% `b` (JOINTS_0 [0,0,0,0]); WEIGHTS_0 [1,0,0,0]. '
        'Triangles `%s`, closed, volume 1/6.' % TETRA_IDX,
        '- animation `move`: world.translation [1,2,3] -> [1,2,5] over t = 0..1 (LINEAR), and b.rotation '
        'identity -> 90 deg about its local +Y (LINEAR).', '',
        'Rest (bind) global matrices (row-major, column vectors): `a` is at (-1, 2, 3), `b` at (-1, 3, 3).', '',
        '    G_a(bind) =', mat_rows(Gb[1]), '', '    G_b(bind) =', mat_rows(Gb[2]), '',
        'At t = 1: world is moved by (0,0,2) in scene space, and b\'s local +Y maps to world +Z (world rotation '
        'Rz90 * a\'s Rx90 maps (0,1,0) -> (0,0,1)), so:', '',
        '    G_a(t=1) =', mat_rows(G1[1]), '', '    G_b(t=1) =', mat_rows(G1[2]), '',
        'Expected skinned positions: in bind pose every vertex is exactly its mesh position (G * IBM = I; the '
        '[100,0,0] must not appear). At t = 1: a-vertices move by (0,0,2); b-vertices rotate +90 deg about the '
        'world +Z axis through b\'s bind position (-1,3,3), then move by (0,0,2) '
        '(rotation (x,y) -> (-y,x) about (-1,3)):', '',
    ]
    rows = [('v%d' % v, fexact(TETRA_POS[v]), fvec(bind[v]), fvec(P05[v]), fvec(P1[v])) for v in range(4)]
    lines += md_table(('vertex', 'mesh position', 'bind pose', 't = 0.5 (45 deg, +1 z)', 't = 1'), rows) + ['']
    lines += feature_common(a)
    doc_section('features/hierarchy.gltf', lines)


def make_sparse():
    b = Builder()
    base = [tuple(0.5 * c for c in p) for p in CUBE_POS]
    sp_idx, sp_val = [2, 7], [(0.0, 1.0, 0.0), (1.0, 1.0, 1.0)]
    final = list(base)
    for i, v in zip(sp_idx, sp_val):
        final[i] = v
    mn, mx = minmax(final)
    bv = b.view(pack_rows(base, FLOAT), target=ARRAY_BUFFER)
    iv = b.view(pack_rows(as_rows(sp_idx), USHORT))
    vv = b.view(pack_rows(sp_val, FLOAT))
    pos_acc = b.accessor(bv, FLOAT, 'VEC3', 8, mn=mn, mx=mx, sparse={
        'count': 2, 'indices': {'bufferView': iv, 'componentType': USHORT}, 'values': {'bufferView': vv}})
    # Morph target: no bufferView (all zeros) + one sparse element (vertex 5 += (0, 0.5, 0)).
    morph = [(0.0, 0.0, 0.0)] * 8
    morph[5] = (0.0, 0.5, 0.0)
    tmn, tmx = minmax(morph)
    miv = b.view(pack_rows([(5,)], UBYTE))
    mvv = b.view(pack_rows([(0.0, 0.5, 0.0)], FLOAT))
    tgt_acc = b.accessor(None, FLOAT, 'VEC3', 8, mn=tmn, mx=tmx, sparse={
        'count': 1, 'indices': {'bufferView': miv, 'componentType': UBYTE}, 'values': {'bufferView': mvv}})
    nrm = [tuple(f32(c) for c in normalize(sub(p, (0.25, 0.25, 0.25)))) for p in final]
    at = {'POSITION': pos_acc}
    at.update(skinned_attrs(b, None, nrm, [(0, 0, 0, 0)] * 8, [(1.0, 0.0, 0.0, 0.0)] * 8))
    idx = b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER)
    add_mesh(b, 'sparse_cube', [{'attributes': at, 'indices': idx, 'mode': 4, 'targets': [{'POSITION': tgt_acc}]}])
    b.doc['meshes'][0]['weights'] = [0.5]
    b.doc['nodes'] = [{'name': 'cube', 'mesh': 0, 'skin': 0}, {'name': 'j'}]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm([mat_identity()]), 'joints': [1]}]
    add_channel_anim(b, 'move', [(1, 'translation', [0.0, 1.0], [(0.0, 0.0, 0.0), (0.0, 0.0, 1.0)], 'LINEAR')])
    write_gltf(b, 'features/sparse.gltf', 'sparse POSITION + bufferView-less sparse morph target')
    a = Asset('features/sparse.gltf')
    got = a.read(pos_acc)
    assert got == final, got
    rest = skinned(a, 0, {})[0]
    P1 = skinned(a, 0, pose_at(a, 0, 1.0))[0]
    expect_rest = [add(p, scale(d, 0.5)) for p, d in zip(final, morph)]
    for v in range(8):
        check('sparse rest v%d' % v, rest[v], expect_rest[v], 1e-12)
        check('sparse t=1 v%d' % v, P1[v], add(expect_rest[v], (0, 0, 1)), 1e-12)
    tl, _ = topo_lines(a)
    lines = [
        'POSITION is accessor %d: a sparse accessor on a base bufferView holding the unit cube scaled by 0.5 '
        '(vertex i = 0.5 * cube vertex i), with sparse.count 2, indices UNSIGNED_SHORT [2, 7], values '
        '[(0,1,0), (1,1,1)]. min/max describe the substituted data.' % pos_acc,
        'The single morph target\'s POSITION is accessor %d: **no bufferView** (all zeros) plus sparse.count 1, '
        'indices UNSIGNED_BYTE [5], values [(0, 0.5, 0)]. mesh.weights = [0.5].' % tgt_acc, '',
        'Same triangles as the unit cube; still one CLOSED component after welding.', '']
    rows = [(v, fexact(base[v]), fexact(got[v]), fexact(morph[v]), fexact(rest[v]), fexact(P1[v])) for v in range(8)]
    lines += md_table(('vertex', 'base bufferView', 'POSITION after sparse', 'morph delta', 'bind pose (0.5*delta)',
                       't = 1 (joint +z 1)'), rows)
    lines += ['', 'Topology:', ''] + tl + ['']
    lines += feature_common(a, ['Animation `move` translates `j` from [0,0,0] to [0,0,1] over 1 s, so t = 1 adds '
                                '(0,0,1). The mesh default weights [0.5] apply (nothing animates weights).', ''])
    doc_section('features/sparse.gltf', lines)


def make_interleaved():
    b = Builder()
    uvs = [(p[0], p[2]) for p in CUBE_POS]
    vtx = b''.join(struct.pack('<3f3f2f', *(p + n + t)) for p, n, t in zip(CUBE_POS, CUBE_NRM, uvs))
    v0 = b.view(vtx, target=ARRAY_BUFFER, stride=32)
    mn, mx = minmax(CUBE_POS)
    at = {'POSITION': b.accessor(v0, FLOAT, 'VEC3', 8, 0, mn=mn, mx=mx),
          'NORMAL': b.accessor(v0, FLOAT, 'VEC3', 8, 12),
          'TEXCOORD_0': b.accessor(v0, FLOAT, 'VEC2', 8, 24)}
    wtop = [int(round(65535 * i / 7.0)) for i in range(8)]
    jw = []
    for i, w in enumerate(wtop):
        if w == 0:
            jw.append(((0, 0, 0, 0), (65535, 0, 0, 0)))
        elif w == 65535:
            jw.append(((1, 0, 0, 0), (65535, 0, 0, 0)))
        else:
            jw.append(((0, 1, 0, 0), (65535 - w, w, 0, 0)))
    skin_data = b''.join(struct.pack('<4H4H', *(j + w)) for j, w in jw)
    v1 = b.view(skin_data, target=ARRAY_BUFFER, stride=16)
    at['JOINTS_0'] = b.accessor(v1, USHORT, 'VEC4', 8, 0)
    at['WEIGHTS_0'] = b.accessor(v1, USHORT, 'VEC4', 8, 8, normalized=True)
    idx = b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER)
    add_mesh(b, 'cube', [{'attributes': at, 'indices': idx, 'mode': 4}])
    b.doc['nodes'] = [{'name': 'cube', 'mesh': 0, 'skin': 0}, {'name': 'root', 'children': [2]},
                      {'name': 'top', 'translation': [0.0, 1.0, 0.0]}]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm(bind_ibms(b, [1, 2])), 'joints': [1, 2]}]
    add_channel_anim(b, 'lift', [(2, 'translation', [0.0, 1.0], [(0.0, 1.0, 0.0), (0.0, 2.0, 0.0)], 'LINEAR')])
    write_gltf(b, 'features/interleaved.gltf', 'interleaved vertex attributes (stride 32 and 16)')
    a = Asset('features/interleaved.gltf')
    assert a.read(at['POSITION']) == CUBE_POS and a.read(at['NORMAL']) == CUBE_NRM
    P1 = skinned(a, 0, pose_at(a, 0, 1.0))[0]
    rows = []
    for i in range(8):
        wt = wtop[i] / 65535.0
        check('interleaved v%d' % i, P1[i], add(CUBE_POS[i], (0, wt, 0)), 1e-12)
        rows.append((i, fexact(CUBE_POS[i]), list(jw[i][0]), list(jw[i][1]), '%.9f' % wt, fvec(P1[i])))
    lines = [
        'Cube with two interleaved vertex buffer views:', '',
        '- bufferView 0 (target ARRAY_BUFFER, byteStride 32): per vertex POSITION (byteOffset 0, 12 bytes), '
        'NORMAL (byteOffset 12), TEXCOORD_0 (byteOffset 24, value (x, z) of the position).',
        '- bufferView 1 (target ARRAY_BUFFER, byteStride 16): JOINTS_0 UNSIGNED_SHORT VEC4 (byteOffset 0) and '
        'WEIGHTS_0 normalized UNSIGNED_SHORT VEC4 (byteOffset 8). Raw weights sum to exactly 65535 per vertex.',
        '- joints: node 1 `root` (skin joint 0, at origin), node 2 `top` (skin joint 1, child of root, '
        'translation [0,1,0], IBM translate(0,-1,0)). Vertex i has w_top = round(65535*i/7)/65535 '
        '(vertex 0 is 100% root stored as joints [0,0,0,0] weights [65535,0,0,0]; vertex 7 is 100% top stored '
        'as joints [1,0,0,0] weights [65535,0,0,0]).',
        '- animation `lift`: top.translation [0,1,0] -> [0,2,0] over 1 s, so at t = 1 vertex i moves by '
        '(0, w_top_i, 0).', '']
    lines += md_table(('vertex', 'position', 'JOINTS_0', 'WEIGHTS_0 raw', 'w_top', 't = 1'), rows) + ['']
    lines += feature_common(a)
    doc_section('features/interleaved.gltf', lines)


def make_nonindexed():
    b = Builder()
    pos, nrm = [], []
    for t in CUBE_TRIS:
        n = normalize(cross(sub(CUBE_POS[t[1]], CUBE_POS[t[0]]), sub(CUBE_POS[t[2]], CUBE_POS[t[0]])))
        for v in t:
            pos.append(CUBE_POS[v])
            nrm.append(tuple(f32(c) + 0.0 for c in n))
    at = skinned_attrs(b, pos, nrm, [(0, 0, 0, 0)] * 36, [(1.0, 0.0, 0.0, 0.0)] * 36)
    add_mesh(b, 'cube', [{'attributes': at, 'mode': 4}])
    b.doc['nodes'] = [{'name': 'cube', 'mesh': 0, 'skin': 0}, {'name': 'j'}]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm([mat_identity()]), 'joints': [1]}]
    add_channel_anim(b, 'move', [(1, 'translation', [0.0, 1.0], [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0)], 'LINEAR')])
    write_gltf(b, 'features/nonindexed.gltf', 'non-indexed triangle list')
    a = Asset('features/nonindexed.gltf')
    tl, top = topo_lines(a)
    assert top['welded'] == 8 and top['components'][0]['closed']
    P = skinned(a, 0, pose_at(a, 0, 0.5))[0]
    check('nonindexed', P[0], add(pos[0], (1, 0, 0)), 1e-12)
    lines = ['The unit cube as a NON-INDEXED triangle list: no `indices`, 36 vertices, vertex 3k+m is cube vertex '
             'CUBE_IDX[3k+m] (same triangle order as the cube index list above), with flat per-face normals. '
             'Triangles are (0,1,2), (3,4,5), ... After welding: 8 vertices, 1 CLOSED component, volume 1.', '',
             'Animation `move`: j.translation [0,0,0] -> [2,0,0] over 1 s; at t = 0.5 every vertex moves by (1,0,0).', '']
    lines += tl + [''] + feature_common(a)
    doc_section('features/nonindexed.gltf', lines)


def make_morph():
    b = Builder()
    d0 = [(0.0, 1.0, 0.0) if p[1] == 1 else (0.0, 0.0, 0.0) for p in CUBE_POS]
    d1 = [(1.0, 0.0, 0.0) if p[0] == 1 else (0.0, 0.0, 0.0) for p in CUBE_POS]
    at = skinned_attrs(b, CUBE_POS, CUBE_NRM, [(0, 0, 0, 0)] * 8, [(1.0, 0.0, 0.0, 0.0)] * 8)
    targets = [{'POSITION': b.data(d, FLOAT, 'VEC3', ARRAY_BUFFER, bounds=True)} for d in (d0, d1)]
    idx = b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER)
    add_mesh(b, 'cube', [{'attributes': at, 'indices': idx, 'mode': 4, 'targets': targets}])
    b.doc['meshes'][0]['weights'] = [0.5, 0.0]
    b.doc['nodes'] = [{'name': 'cube', 'mesh': 0, 'skin': 0}, {'name': 'j'}]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm([mat_identity()]), 'joints': [1]}]
    add_channel_anim(b, 'morph', [
        (0, 'weights', [0.0, 1.0], [(0.0, 0.0), (1.0, 0.5)], 'LINEAR'),
        (1, 'rotation', [0.0, 0.5, 1.0], [quat_axis_angle((0.0, 1.0, 0.0), d) for d in (0.0, 90.0, 180.0)], 'LINEAR'),
    ])
    write_gltf(b, 'features/morph.gltf', 'morph targets + animated weights, then skinning')
    a = Asset('features/morph.gltf')
    rest = skinned(a, 0, {})[0]
    P = skinned(a, 0, pose_at(a, 0, 0.5))[0]
    for v in range(8):
        m = add(add(CUBE_POS[v], scale(d0[v], 0.5)), scale(d1[v], 0.25))
        check('morph v%d' % v, P[v], (m[2], m[1], -m[0]), 1e-6)
        check('morph rest v%d' % v, rest[v], add(CUBE_POS[v], scale(d0[v], 0.5)), 1e-12)
    check('morph v7', P[7], (1, 1.5, -1.25), 1e-6)
    rows = [(v, fexact(CUBE_POS[v]), fexact(d0[v]), fexact(d1[v]), fexact(rest[v]),
             fexact(add(add(CUBE_POS[v], scale(d0[v], 0.5)), scale(d1[v], 0.25))), fvec(P[v])) for v in range(8)]
    lines = ['Cube with two morph targets (POSITION deltas; accessors with min/max): target 0 moves the y = 1 '
             'vertices (2, 3, 6, 7) by (0,1,0); target 1 moves the x = 1 vertices (1, 3, 5, 7) by (1,0,0). '
             'mesh.weights (defaults) = [0.5, 0].', '',
             'Animation `morph`: channel 0 animates node 0 `cube` .weights LINEAR t = 0 -> [0, 0], t = 1 -> [1, 0.5] '
             '(output accessor: 4 floats, key-major); channel 1 rotates joint `j` about +Y: t = 0, 0.5, 1 -> 0, 90, '
             '180 deg (LINEAR).', '',
             'Order of operations: morph first, then skin. At t = 0.5 the weights are [0.5, 0.25] and j is exactly '
             '90 deg about +Y ((x,y,z) -> (z, y, -x)); e.g. vertex 7: morphed (1.25, 1.5, 1) -> skinned '
             '**(1, 1.5, -1.25)**. Skin-then-morph would give (1.25, 1.5, -1) instead. Bind pose (no animation) '
             'uses the default weights [0.5, 0].', '']
    lines += md_table(('vertex', 'rest', 'target 0', 'target 1', 'bind pose (w = 0.5, 0)', 'morphed t=0.5',
                       'skinned t=0.5'), rows) + ['']
    lines += feature_common(a)
    doc_section('features/morph.gltf', lines)


def make_two_skins():
    b = Builder()
    at0 = skinned_attrs(b, CUBE_POS, CUBE_NRM, [(0, 0, 0, 0)] * 8, [(1.0, 0.0, 0.0, 0.0)] * 8)
    add_mesh(b, 'cube', [{'attributes': at0, 'indices': b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER),
                          'mode': 4}])
    at1 = skinned_attrs(b, TETRA_POS, TETRA_NRM, [(0, 0, 0, 0), (0, 0, 0, 0), (1, 0, 0, 0), (1, 0, 0, 0)],
                        [(1.0, 0.0, 0.0, 0.0)] * 4)
    add_mesh(b, 'tetra', [{'attributes': at1, 'indices': b.data(TETRA_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER),
                           'mode': 4}])
    b.doc['nodes'] = [
        {'name': 'cube_A', 'mesh': 0, 'skin': 0},
        {'name': 'tetra_B', 'mesh': 1, 'skin': 1},
        {'name': 'cube_B', 'mesh': 0, 'skin': 1},
        {'name': 'A_root'},
        {'name': 'B_root', 'children': [5]},
        {'name': 'B_tip', 'translation': [0.0, 0.0, 1.0]},
    ]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1, 2, 3, 4]}]
    b.doc['skins'] = [{'name': 'skin_A', 'inverseBindMatrices': b.ibm(bind_ibms(b, [3])), 'joints': [3]},
                      {'name': 'skin_B', 'inverseBindMatrices': b.ibm(bind_ibms(b, [4, 5])), 'joints': [4, 5]}]
    add_channel_anim(b, 'move', [
        (3, 'translation', [0.0, 1.0], [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], 'LINEAR'),
        (4, 'translation', [0.0, 1.0], [(0.0, 0.0, 0.0), (0.0, 1.0, 0.0)], 'LINEAR'),
        (5, 'translation', [0.0, 1.0], [(0.0, 0.0, 1.0), (0.0, 0.0, 2.0)], 'LINEAR'),
    ])
    write_gltf(b, 'features/two_skins.gltf', 'two skins, one mesh shared by two skinned nodes')
    a = Asset('features/two_skins.gltf')
    pose = pose_at(a, 0, 1.0)
    A, T, B = skinned(a, 0, pose)[0], skinned(a, 1, pose)[0], skinned(a, 2, pose)[0]
    for v in range(8):
        check('cube_A', A[v], add(CUBE_POS[v], (1, 0, 0)), 1e-12)
        check('cube_B', B[v], add(CUBE_POS[v], (0, 1, 0)), 1e-12)
    for v, d in enumerate([(0, 1, 0), (0, 1, 0), (0, 1, 1), (0, 1, 1)]):
        check('tetra_B', T[v], add(TETRA_POS[v], d), 1e-12)
    lines = ['Three skinned mesh nodes, two skins, two independent skeletons, one mesh instanced twice:', '',
             '- node 0 `cube_A`: mesh 0 `cube` (8 vertices, 12 triangles), skin 0 `skin_A` (joints [3] = A_root).',
             '- node 1 `tetra_B`: mesh 1 `tetra` (4 vertices, 4 triangles; v0, v1 -> skin joint 0, v2, v3 -> skin '
             'joint 1), skin 1 `skin_B` (joints [4, 5] = B_root, B_tip).',
             '- node 2 `cube_B`: **the same mesh 0** with skin 1 (its JOINTS_0 are all 0, valid for both skins).',
             '- nodes 3 `A_root`, 4 `B_root` (child 5), 5 `B_tip` (translation [0,0,1], IBM translate(0,0,-1)).',
             '- skinned mesh nodes in node order: 0, 1, 2 -> vertex counts 8, 4, 8 (20 total), triangles 12, 4, 12.',
             '- animation `move` (t = 0..1, LINEAR): A_root [0,0,0] -> [1,0,0]; B_root [0,0,0] -> [0,1,0]; B_tip '
             '[0,0,1] -> [0,0,2].', '',
             'Expected at t = 1: cube_A = cube + (1,0,0); cube_B = cube + (0,1,0) (same mesh, different skin, '
             'different result); tetra_B v0, v1 + (0,1,0), v2, v3 + (0,1,1): v0 %s, v1 %s, v2 %s, v3 %s.'
             % tuple(fexact(p) for p in T), '']
    lines += feature_common(a)
    doc_section('features/two_skins.gltf', lines)


def make_two_sets():
    b = Builder()
    box = [(2.0 * p[0], p[1], p[2]) for p in CUBE_POS]
    nrm = [tuple(f32(c) for c in normalize(sub(p, (1.0, 0.5, 0.5)))) for p in box]
    j0, w0 = [(0, 1, 2, 3)] * 8, [(0.25, 0.125, 0.125, 0.125)] * 8
    j1, w1 = [(4, 0, 0, 0)] * 8, [(0.375, 0.0, 0.0, 0.0)] * 8
    at = skinned_attrs(b, box, nrm, j0, w0)
    at.update(skinned_attrs(b, None, None, j1, w1, set_index=1))
    add_mesh(b, 'box', [{'attributes': at, 'indices': b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER),
                         'mode': 4}])
    rests = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 1.0, 1.0)]
    moves = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 1.0, 1.0)]
    b.doc['nodes'] = [{'name': 'box', 'mesh': 0, 'skin': 0}, {'name': 'root', 'children': [2, 3, 4, 5]}]
    b.doc['nodes'] += [{'name': 'j%d' % (k + 1), 'translation': list(r)} for k, r in enumerate(rests)]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm(bind_ibms(b, [1, 2, 3, 4, 5])),
                       'joints': [1, 2, 3, 4, 5]}]
    add_channel_anim(b, 'spread', [(2 + k, 'translation', [0.0, 1.0], [rests[k], add(rests[k], moves[k])], 'LINEAR')
                                   for k in range(4)])
    write_gltf(b, 'features/two_sets.gltf', 'JOINTS_0/1 + WEIGHTS_0/1 (8 influences, 5 joints)')
    a = Asset('features/two_sets.gltf')
    P = skinned(a, 0, pose_at(a, 0, 1.0))[0]
    for v in range(8):
        check('two_sets', P[v], add(box[v], (0.5, 0.5, 0.5)), 1e-12)
    tl, _ = topo_lines(a)
    lines = ['Box 2 x 1 x 1: vertex i = (2*(i&1), (i>>1)&1, (i>>2)&1), cube triangles, closed, volume 2. Eight '
             'influence slots per vertex in two sets, 5 of them non-zero (all 5 joints; same for every vertex):', '',
             '- JOINTS_0 [0,1,2,3], WEIGHTS_0 [0.25, 0.125, 0.125, 0.125]',
             '- JOINTS_1 [4,0,0,0], WEIGHTS_1 [0.375, 0, 0, 0]   (sum over both sets = 1.0; zero slots name joint 0)',
             '- skin joints [1..5] = root, j1, j2, j3, j4 (skin joint k = node k+1); j1..j4 are children of root at '
             'rest translations (1,0,0), (0,1,0), (0,0,1), (1,1,1); IBMs = translate(-rest).',
             '- animation `spread`: j_k translation rest -> rest + d_k over 1 s, d = (1,0,0), (0,1,0), (0,0,1), '
             '(1,1,1).', '',
             'Expected at t = 1: every vertex moves by 0.125*(1,0,0) + 0.125*(0,1,0) + 0.125*(0,0,1) + '
             '0.375*(1,1,1) = **(0.5, 0.5, 0.5)**; e.g. vertex 7 (2,1,1) -> (2.5, 1.5, 1.5). A loader that ignores '
             'set 1 (and does not renormalize) would get (0.125, 0.125, 0.125); one that ignores set 1 and '
             'renormalizes would get (0.2, 0.2, 0.2).', '']
    lines += tl + [''] + feature_common(a)
    doc_section('features/two_sets.gltf', lines)


def make_unnormalized():
    bad = [1, 4, 6]
    w = [(0.4, 0.4, 0.0, 0.0) if i in bad else (0.5, 0.5, 0.0, 0.0) for i in range(8)]
    b = Builder()
    at = skinned_attrs(b, CUBE_POS, CUBE_NRM, [(0, 1, 0, 0)] * 8, w)
    add_mesh(b, 'cube', [{'attributes': at, 'indices': b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER),
                          'mode': 4}])
    b.doc['nodes'] = [{'name': 'cube', 'mesh': 0, 'skin': 0}, {'name': 'root', 'children': [2]}, {'name': 'mover'}]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm([mat_identity()] * 2), 'joints': [1, 2]}]
    add_channel_anim(b, 'move', [(2, 'translation', [0.0, 1.0], [(0.0, 0.0, 0.0), (2.0, 0.0, 0.0)], 'LINEAR')])
    write_gltf(b, 'features/unnormalized.gltf', 'float weights summing to 0.8 on 3 vertices')
    a = Asset('features/unnormalized.gltf')
    Pn = skinned(a, 0, pose_at(a, 0, 1.0), renormalize=True)[0]
    Pr = skinned(a, 0, pose_at(a, 0, 1.0))[0]
    ws = a.read(at['WEIGHTS_0'])
    count = sum(1 for r in ws if abs(sum(r) - 1.0) > 1e-3)
    assert count == 3
    rows = []
    for v in range(8):
        check('unnorm renorm', Pn[v], add(CUBE_POS[v], (1, 0, 0)), 1e-6)
        rows.append((v, fexact(CUBE_POS[v]), fexact(ws[v]), '%.7f' % sum(ws[v]), fvec(Pn[v]), fvec(Pr[v])))
    lines = ['Cube, two joints: node 1 `root` (skin joint 0, static, identity IBM) and node 2 `mover` (skin joint 1, '
             'child of root at the origin, identity IBM). JOINTS_0 = [0,1,0,0], float WEIGHTS_0 = [0.5, 0.5, 0, 0] '
             'except vertices **1, 4, 6 (count 3)** which have [0.4, 0.4, 0, 0] (sum 0.8, stored as float32 0.4 + '
             '0.4). Animation `move`: mover.translation [0,0,0] -> [2,0,0] over 1 s.', '',
             'Expected at t = 1 after renormalizing each vertex\'s weights to sum 1: every vertex moves by (1,0,0). '
             'Without renormalization vertices 1, 4, 6 would land at 0.8*p + (0.8, 0, 0).', '',
             'glTF-Validator reports ACCESSOR_WEIGHTS_NON_NORMALIZED errors for this file by design (3 of them).', '']
    lines += md_table(('vertex', 'rest', 'WEIGHTS_0', 'sum', 't=1 renormalized', 't=1 raw (not renormalized)'), rows)
    lines += [''] + feature_common(a)
    doc_section('features/unnormalized.gltf', lines)


def make_multi_anim():
    b = cube_builder()
    add_channel_anim(b, 'idle', [(1, 'translation', [0.0, 1.0], [(0.0, 0.0, 0.0), (0.0, 0.25, 0.0)], 'LINEAR')])
    add_channel_anim(b, 'jump', [(1, 'translation', [0.5, 1.5, 2.5],
                                  [(0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 0.0)], 'LINEAR')])
    write_gltf(b, 'features/multi_anim.gltf', 'two animations with different key ranges')
    a = Asset('features/multi_anim.gltf')
    exp = [(0, 0.5, (0, 0.125, 0)), (0, 1.0, (0, 0.25, 0)), (0, 2.0, (0, 0.25, 0)), (1, 0.0, (0, 0, 0)),
           (1, 1.0, (0, 0.5, 0)), (1, 1.5, (0, 1, 0)), (1, 2.0, (0, 0.5, 0)), (1, 2.5, (0, 0, 0))]
    rows = []
    for ai, t, d in exp:
        check('multi %d %g' % (ai, t), skinned(a, 0, pose_at(a, ai, t))[0][7], add((1, 1, 1), d), 1e-12)
        rows.append(('%d `%s`' % (ai, a.doc['animations'][ai]['name']), '%g' % t, fexact(d),
                     fexact(skinned(a, 0, pose_at(a, ai, t))[0][7])))
    lines = ['Cube + joint `j` with two animations that both translate `j`:', '',
             '- animations[0] `idle`: keys t = 0, 1 (range [0, 1], duration 1 s): [0,0,0] -> [0,0.25,0].',
             '- animations[1] `jump`: keys t = 0.5, 1.5, 2.5 (range [0.5, 2.5], duration 2 s, starts at 0.5): '
             '[0,0,0] -> [0,1,0] -> [0,0,0].', '',
             'Expected translation of j (= displacement of every vertex; vertex 7 rest (1,1,1)). Outside a clip\'s '
             'key range the value clamps to the nearest key:', '']
    lines += md_table(('animation', 't', 'translation', 'vertex 7'), rows) + [''] + feature_common(a)
    doc_section('features/multi_anim.gltf', lines)


def make_bind_only():
    b = cube_builder(joint_node_extra={'translation': [0.0, 1.0, 0.0]})
    write_gltf(b, 'features/bind_only.gltf', 'skinned cube without animation')
    a = Asset('features/bind_only.gltf')
    P = skinned(a, 0, {})[0]
    for v in range(8):
        check('bind_only', P[v], CUBE_POS[v], 1e-12)
    lines = ['Skinned cube with **no animations array**. Joint `j` sits at translation [0,1,0] with IBM '
             'translate(0,-1,0), so skinning in the rest pose reproduces the mesh positions exactly (vertex i = '
             'cube vertex i). A tool that processes "every animation frame" should handle zero animations '
             '(e.g. bind pose only, or a clear message).', ''] + feature_common(a)
    doc_section('features/bind_only.gltf', lines)


# ---------------------------------------------------------------------------
# 5. bad/: malformed files, one defect each
# ---------------------------------------------------------------------------
def bad_template(skin=True):
    """Minimal valid skinned cube (data-URI buffer) that each bad file breaks once.

    accessors: 0 POSITION, 1 NORMAL, 2 JOINTS_0, 3 WEIGHTS_0, 4 indices,
               5 IBM, 6 animation input (3 keys), 7 animation output (VEC3)
    bufferViews: one per accessor, same index."""
    b = Builder()
    if skin:
        at = skinned_attrs(b, CUBE_POS, CUBE_NRM, [(0, 0, 0, 0)] * 8, [(1.0, 0.0, 0.0, 0.0)] * 8)
    else:
        at = skinned_attrs(b, CUBE_POS, CUBE_NRM, None, None)
    add_mesh(b, 'cube', [{'attributes': at, 'indices': b.data(CUBE_IDX, USHORT, 'SCALAR', ELEMENT_ARRAY_BUFFER),
                          'mode': 4}])
    b.doc['nodes'] = [{'name': 'cube', 'mesh': 0}, {'name': 'j'}]
    b.doc['scene'] = 0
    b.doc['scenes'] = [{'name': 'scene', 'nodes': [0, 1]}]
    if skin:
        b.doc['nodes'][0]['skin'] = 0
        b.doc['skins'] = [{'name': 'skin', 'inverseBindMatrices': b.ibm([mat_identity()]), 'joints': [1]}]
    add_channel_anim(b, 'move', [(1, 'translation', [0.0, 0.5, 1.0],
                                  [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (1.0, 0.0, 0.0)], 'LINEAR')])
    return b


def elem_offset(b, ai, elem, comp=0):
    a = b.doc['accessors'][ai]
    v = b.doc['bufferViews'][a['bufferView']]
    fmt = '<' + COMP_FMT[a['componentType']] * NCOMP[a['type']]
    stride = v.get('byteStride', struct.calcsize(fmt))
    return v['buffer'], v['byteOffset'] + a.get('byteOffset', 0) + elem * stride + comp * struct.calcsize(
        '<' + COMP_FMT[a['componentType']])


def patch(b, ai, elem, comp, value):
    buf, off = elem_offset(b, ai, elem, comp)
    ct = b.doc['accessors'][ai]['componentType']
    struct.pack_into('<' + COMP_FMT[ct], b.bins[buf], off, value)


BAD = []  # (file, defect, expected substring)

# What gltf-validator 2.0.0-dev.3.10 reported for each bad file (observed, static).
BAD_VALIDATOR = {
    'syntax.gltf': 'INVALID_JSON',
    'missing_bin.gltf': 'IO_ERROR',
    'short_bin.gltf': 'BUFFER_BYTE_LENGTH_MISMATCH',
    'accessor_range.gltf': 'ACCESSOR_TOO_LONG',
    'view_range.gltf': 'BUFFER_VIEW_TOO_LONG',
    'count_mismatch.gltf': 'MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT',
    'index_range.gltf': 'ACCESSOR_INDEX_OOB',
    'joint_range.gltf': 'ACCESSOR_JOINTS_INDEX_OOB (+ WEIGHTS_NON_NORMALIZED: the out-of-range joint\'s weight is not counted)',
    'nan_position.gltf': 'ACCESSOR_INVALID_FLOAT',
    'inf_weight.gltf': 'ACCESSOR_INVALID_FLOAT (+ WEIGHTS_NON_NORMALIZED, sum Infinity)',
    'nan_ibm.gltf': 'ACCESSOR_INVALID_FLOAT',
    'singular_ibm.gltf': 'ACCESSOR_INVALID_IBM',
    'no_joints.gltf': 'EMPTY_ENTITY at /skins/0/joints',
    'times_order.gltf': 'ACCESSOR_ANIMATION_INPUT_NON_INCREASING',
    'output_length.gltf': 'ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT',
    'cycle.gltf': 'NODE_LOOP x2 (+ SCENE_NON_ROOT_NODE)',
    'draco.gltf': 'valid glTF (info UNSUPPORTED_EXTENSION)',
    'quantized.gltf': 'valid glTF',
    'lines.gltf': 'valid glTF',
    'no_skin.gltf': 'valid glTF',
    'no_weights.gltf': 'MESH_PRIMITIVE_JOINTS_WEIGHTS_MISMATCH, NODE_SKIN_WITH_NON_SKINNED_MESH',
    'huge_count.gltf': 'ACCESSOR_TOO_LONG (+ MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT x3)',
    'truncated.glb': 'GLB_UNEXPECTED_END_OF_CHUNK_DATA',
}


def bad(name, defect, expect, b=None, raw=None):
    BAD.append((name, defect, expect))
    what = 'bad: ' + (defect if len(defect) <= 75 else defect[:72] + '...')
    if raw is not None:
        write_bytes('bad/' + name, raw, what)
    else:
        write_gltf(b, 'bad/' + name, what)


def make_bad():
    # JSON syntax error: the comma after "version" is removed (line 3 of the file).
    b = bad_template()
    bins = b.padded_bins()
    b.doc['buffers'] = [{'uri': 'data:application/octet-stream;base64,' + base64.b64encode(bins[0]).decode(),
                         'byteLength': len(bins[0])}]
    text = dumps(b.doc)
    assert '"version": "2.0",\n' in text
    text = text.replace('"version": "2.0",\n', '"version": "2.0"\n', 1)
    bad('syntax.gltf', 'JSON syntax error: missing comma after "version": "2.0" (end of line 3)', '`JSON` '
        '(case-insensitive; ideally with line 4 / byte offset)', raw=text.encode())

    b = bad_template()
    stale = os.path.join(OUT, 'bad', 'missing_bin.bin')
    if os.path.exists(stale):
        os.remove(stale)
    write_gltf(b, 'bad/missing_bin.gltf', 'external buffer file does not exist', bin_names=['missing_bin.bin'],
               bin_cut='skip')
    BAD.append(('missing_bin.gltf', 'buffers[0].uri = "missing_bin.bin", which does not exist', '`buffers[0]`'))

    b = bad_template()
    write_gltf(b, 'bad/short_bin.gltf', 'external buffer shorter than byteLength', bin_names=['short_bin.bin'],
               bin_cut=16)
    full = b.doc['buffers'][0]['byteLength']
    BAD.append(('short_bin.gltf + short_bin.bin', 'buffers[0].byteLength = %d but short_bin.bin has %d bytes'
                % (full, full - 16), '`buffers[0]`'))

    b = bad_template()
    b.doc['accessors'][0]['byteOffset'] = 12
    bad('accessor_range.gltf', 'accessors[0] (POSITION) byteOffset 12: 12 + 8*12 = 108 > bufferViews[0].byteLength 96',
        '`accessors[0]`', b)

    b = bad_template()
    b.doc['bufferViews'][7]['byteLength'] += 64
    bad('view_range.gltf', 'bufferViews[7] (animation output) byteLength +64 runs past the end of buffers[0]',
        '`bufferViews[7]`', b)

    b = bad_template()
    b.doc['accessors'][2]['count'] = 7
    bad('count_mismatch.gltf', 'JOINTS_0 (accessors[2]) count 7 but POSITION count 8',
        '`meshes[0].primitives[0]` (ideally also naming JOINTS_0)', b)

    b = bad_template()
    patch(b, 4, 5, 0, 8)
    bad('index_range.gltf', 'indices (accessors[4]) element 5 = 8, but the primitive has 8 vertices (0..7)',
        '`meshes[0].primitives[0].indices`', b)

    b = bad_template()
    patch(b, 2, 3, 0, 1)
    bad('joint_range.gltf', 'JOINTS_0 (accessors[2]) vertex 3 = [1,0,0,0] with weight 1, but skins[0] has 1 joint',
        '`JOINTS_0` (e.g. "meshes[0].primitives[0].attributes.JOINTS_0 ... skins[0]")', b)

    b = bad_template()
    patch(b, 0, 5, 0, float('nan'))
    bad('nan_position.gltf', 'POSITION (accessors[0]) vertex 5 x = NaN', '`accessors[0]`', b)

    b = bad_template()
    patch(b, 3, 2, 0, float('inf'))
    bad('inf_weight.gltf', 'WEIGHTS_0 (accessors[3]) vertex 2 component 0 = +Infinity', '`accessors[3]`', b)

    b = bad_template()
    patch(b, 5, 0, 12, float('nan'))
    bad('nan_ibm.gltf', 'inverse bind matrix (accessors[5]) element 12 (translation x) = NaN', '`accessors[5]`', b)

    b = bad_template()
    for c in range(16):
        patch(b, 5, 0, c, 0.0)
    bad('singular_ibm.gltf', 'inverse bind matrix 0 (accessors[5]) is all zeros (not invertible, not affine)',
        '`skins[0].inverseBindMatrices`', b)

    b = bad_template()
    b.doc['skins'][0]['joints'] = []
    del b.doc['skins'][0]['inverseBindMatrices']
    bad('no_joints.gltf', 'skins[0].joints = [] (no inverseBindMatrices either; accessors[5] left unused)',
        '`skins[0].joints`', b)

    b = bad_template()
    patch(b, 6, 1, 0, 1.0)
    patch(b, 6, 2, 0, 0.5)
    bad('times_order.gltf', 'animation input (accessors[6]) = [0, 1, 0.5], not strictly increasing (min/max still '
        '[0]/[1])', '`animations[0].samplers[0].input`', b)

    b = bad_template()
    b.doc['accessors'][7]['count'] = 2
    bad('output_length.gltf', 'LINEAR sampler with 3 input keys but output (accessors[7]) count 2',
        '`animations[0].samplers[0].output`', b)

    b = bad_template()
    b.doc['nodes'][1]['children'] = [2]
    b.doc['nodes'].append({'name': 'k', 'children': [1]})
    bad('cycle.gltf', 'nodes[1] `j` has child 2, nodes[2] `k` has child 1 (cycle 1 -> 2 -> 1)',
        '`nodes[1]` or `nodes[2]` (either; ideally with the word "cycle")', b)

    b = bad_template()
    b.doc['extensionsUsed'] = ['KHR_draco_mesh_compression']
    b.doc['extensionsRequired'] = ['KHR_draco_mesh_compression']
    bad('draco.gltf', 'extensionsRequired ["KHR_draco_mesh_compression"] (data itself is plain)',
        '`KHR_draco_mesh_compression`', b)

    b = bad_template()
    b.doc['extensionsUsed'] = ['KHR_mesh_quantization']
    b.doc['extensionsRequired'] = ['KHR_mesh_quantization']
    bad('quantized.gltf', 'extensionsRequired ["KHR_mesh_quantization"] (data itself is plain float)',
        '`KHR_mesh_quantization`', b)

    b = bad_template()
    b.doc['meshes'][0]['primitives'][0]['mode'] = 1
    bad('lines.gltf', 'meshes[0].primitives[0].mode = 1 (LINES); only 4 (TRIANGLES) is supported',
        '`meshes[0].primitives[0].mode`', b)

    b = bad_template(skin=False)
    bad('no_skin.gltf', 'no skins, no JOINTS_0/WEIGHTS_0; node 0 has a mesh but no skin (nothing to skin; '
        'accessors: 0 POSITION, 1 NORMAL, 2 indices, 3/4 animation)',
        '`skin` (case-insensitive, e.g. "no skinned mesh")', b)

    b = bad_template()
    del b.doc['meshes'][0]['primitives'][0]['attributes']['WEIGHTS_0']
    bad('no_weights.gltf', 'skinned primitive has JOINTS_0 but no WEIGHTS_0 (accessors[3] left unused)',
        '`WEIGHTS_0` (e.g. "meshes[0].primitives[0].attributes: WEIGHTS_0 missing")', b)

    b = bad_template()
    b.doc['accessors'][0]['count'] = 2147483648
    bad('huge_count.gltf', 'accessors[0] (POSITION) count 2147483648 in a 3.6 KB file; note 2147483648 * 12 '
        '= 2^32 * 6 wraps to 0 in 32-bit arithmetic, so the range check must use 64-bit sizes; must not allocate',
        '`accessors[0]`', b)

    with open(os.path.join(OUT, 'twist.glb'), 'rb') as fh:
        head = fh.read(100)
    bad('truncated.glb', 'first 100 bytes of twist.glb (header length says %d bytes)'
        % struct.unpack_from('<I', head, 8)[0], '`GLB` (case-insensitive, e.g. "truncated GLB")', raw=head)

    lines = ['Every file is a minimal variant of one valid template -- a skinned unit cube (data-URI buffer) -- '
             'broken in exactly one way. Template layout: nodes 0 `cube` (mesh 0, skin 0), 1 `j` (joint); scene '
             '[0, 1]; accessors 0 POSITION, 1 NORMAL, 2 JOINTS_0 (UNSIGNED_BYTE), 3 WEIGHTS_0 (FLOAT), 4 indices '
             '(UNSIGNED_SHORT, 36), 5 inverse bind matrices (1 MAT4), 6 animation input [0, 0.5, 1], 7 animation '
             'output (3 VEC3); bufferView i belongs to accessor i; animations[0] `move` translates `j`. '
             '`short_bin` and `missing_bin` use an external buffer file instead of a data URI; `truncated.glb` is '
             'cut from twist.glb. The expected error substring is what a loader test should look for in the '
             'error message (the glTF field path of the offending object).', '']
    lines += md_table(('file', 'defect', 'expected error substring', 'glTF-Validator (observed)'),
                      [('`%s`' % f, d, e, BAD_VALIDATOR[f.split(' ')[0]]) for f, d, e in BAD])
    lines += ['', 'Files marked "valid glTF" are well-formed per the glTF spec and are rejected by volskin policy '
              '(unsupported required extension, non-triangle mode, nothing to skin); the validator codes in the '
              'last column that follow from the single defect (e.g. NODE_LOOP implies SCENE_NON_ROOT_NODE) are '
              'listed for completeness.']
    doc_section('bad/', lines)


# ---------------------------------------------------------------------------
# README
# ---------------------------------------------------------------------------
README_HEAD = '''# volskin test data

Generated by `python3 scripts/make_testdata.py` (Python 3 standard library only). **Do not edit by hand**:
change the script and re-run it. The output is deterministic -- running the script twice produces
byte-identical files -- and every number below was computed by the script from the files it had just
written (read back with an independent mini glTF reader; the closed-form answers quoted in the prose are
asserted by the script).

Conventions for all files: glTF 2.0, Y up, metres, right-handed, counter-clockwise front faces with
outward normals, so a closed mesh has positive signed volume `V = 1/6 * sum over triangles p1 . (p2 x p3)`.
POSITION and NORMAL are float32 VEC3, every mesh has NORMAL, quaternions are `[x, y, z, w]`, matrices are
column-major in the files and printed row-major here. No stored position is a negative zero, and duplicated
(seam / pole / cap) positions are bit-identical float32 values, so "welding" means merging exactly equal
float32 triples. Skinned mesh nodes are scene roots with identity transforms (except hierarchy.gltf, on
purpose), and skinning follows the spec: `p' = sum_i w_i * (G[joint_i] * IBM[joint_i]) * p` with morph
targets applied before skinning and the skinned node's own transform ignored.

Numbers are printed with 6 decimals; compare with a tolerance of about 1e-5 (float32 pipelines) unless a
value is marked exact. "Topology" lines count components by shared vertex index before welding, and by
shared exactly-equal position after welding; a component is CLOSED when every edge has exactly two
triangles using it in opposite directions.

Checking the files with the Khronos glTF-Validator (npm package `gltf-validator`), e.g.:

    npm install --prefix /tmp/gv gltf-validator
    cd testdata && for f in *.gltf *.glb features/*.gltf bad/*.gl*; do node -e '
      const fs = require("fs"), path = require("path"), f = process.argv[1];
      require("/tmp/gv/node_modules/gltf-validator").validateBytes(new Uint8Array(fs.readFileSync(f)), {
        uri: f, maxIssues: 0, writeTimestamp: false,
        externalResourceFunction: u => fs.promises.readFile(path.join(path.dirname(f), decodeURIComponent(u)))
      }).then(r => console.log(f, "errors", r.issues.numErrors, "warnings", r.issues.numWarnings,
        r.issues.messages.map(m => m.code).join(" ")), e => console.log(f, "REJECTED", e));' "$f"; done

'''


def write_readme(validator_note):
    parts = [README_HEAD, validator_note, '\n## Files\n']
    for title, _ in SECTIONS:
        parts.append('- %s\n' % title)
    for title, lines in SECTIONS:
        parts.append('\n## %s\n\n' % title)
        parts.append('\n'.join(lines).rstrip() + '\n')
    write_bytes('README.md', ''.join(parts).encode('utf-8'), 'documentation of every file')


VALIDATOR_NOTE = '''Validator results (gltf-validator 2.0.0-dev.3.10 from npm, maxIssues 0, external buffers
resolved next to the file) -- observed when these files were generated, not re-run by the script:

- every valid file (elbow, twist, creature, features/*): **0 errors**, except
  `features/unnormalized.gltf`, which has exactly the 3 ACCESSOR_WEIGHTS_NON_NORMALIZED errors
  (vertices 1, 4, 6) that it exists to test;
- warnings: only `features/hierarchy.gltf`, NODE_SKINNED_MESH_LOCAL_TRANSFORMS at /nodes/3 (the
  deliberate [100,0,0] on the skinned node, which must be ignored);
- infos: UNUSED_OBJECT for TEXCOORD_0 in elbow, twist, creature (x3) and interleaved (there are no
  materials); no hints.
- `bad/`: see the table in the bad/ section (some are valid glTF that volskin must still refuse).
'''


def main():
    os.makedirs(os.path.join(OUT, 'features'), exist_ok=True)
    os.makedirs(os.path.join(OUT, 'bad'), exist_ok=True)
    make_elbow()
    make_twist()
    make_creature()
    doc_section('features/ (shared cube)', cube_doc_lines())
    make_interp()
    make_slerp()
    make_hierarchy()
    make_sparse()
    make_interleaved()
    make_nonindexed()
    make_morph()
    make_two_skins()
    make_two_sets()
    make_unnormalized()
    make_multi_anim()
    make_bind_only()
    make_bad()
    write_readme(VALIDATOR_NOTE)


if __name__ == '__main__':
    main()
