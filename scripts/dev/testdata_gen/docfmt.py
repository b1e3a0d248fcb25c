"""README formatting: numbers, vectors, matrices, markdown tables and the
per-file node / skin / animation / accessor / topology listings."""

from .gltf_consts import CTYPE_NAME
from .oracle import raw_boundary_edges, raw_components, topology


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
