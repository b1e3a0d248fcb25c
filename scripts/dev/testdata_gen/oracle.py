"""Reference evaluator (the oracle): animation sampling, node globals, linear
blend skinning with morph targets, topology and signed volume -- all in double
precision from what the reader found in a file -- plus the tolerance check
used for the closed-form asserts."""

from .vecmath import (add, cross, dot, mat_apply, mat_from_colmajor, mat_identity, mat_mul, mat_trs, normalize,
                      quat_slerp, scale)


def check(label, got, want, tol=2e-6):
    """Raise AssertionError unless got and want agree component-wise within tol."""
    got, want = tuple(got), tuple(want)
    if len(got) != len(want) or any(abs(g - w) > tol for g, w in zip(got, want)):
        raise AssertionError('%s: got %r, expected %r' % (label, got, want))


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
