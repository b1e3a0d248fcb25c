"""glTF writer: deterministic JSON, a Builder for buffers / buffer views /
accessors, and the .gltf (external or data-URI buffers) and .glb containers."""

import base64
import json
import math
import os
import struct

from .gltf_consts import COMP_FMT, FLOAT, GLB_BIN, GLB_JSON, GLB_MAGIC, NCOMP
from .vecmath import f32, mat_colmajor


GENERATOR = 'volskin scripts/make_testdata.py'

# Top-level glTF keys are always written in this order.
TOP_ORDER = ['asset', 'extensionsUsed', 'extensionsRequired', 'scene', 'scenes', 'nodes',
             'meshes', 'skins', 'animations', 'accessors', 'bufferViews', 'buffers']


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
    """The whole document as text, top-level keys in TOP_ORDER, ending in a newline."""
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


def data_uri(data):
    """A buffer as a base64 data URI."""
    return 'data:application/octet-stream;base64,' + base64.b64encode(data).decode('ascii')


def write_gltf(run, b, relpath, what, bin_names=None, bin_cut=None):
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
                run.write(os.path.join(os.path.dirname(relpath), uri), cut, 'buffer %d of %s%s' % (
                    i, relpath, (' (%d bytes short)' % bin_cut) if bin_cut else ''))
        else:
            uri = data_uri(data)
        b.doc['buffers'].append({'uri': uri, 'byteLength': len(data)})
    run.write(relpath, dumps(b.doc).encode('utf-8'), what)


def glb_bytes(b):
    """GLB v2 container: JSON chunk padded with spaces, one BIN chunk."""
    assert len(b.bins) == 1
    binc = b.padded_bins()[0]
    b.doc['buffers'] = [{'byteLength': len(binc)}]
    js = dumps(b.doc).encode('utf-8')
    js += b' ' * (-len(js) % 4)
    total = 12 + 8 + len(js) + 8 + len(binc)
    return (struct.pack('<4sII', GLB_MAGIC, 2, total) + struct.pack('<II', len(js), GLB_JSON) + js +
            struct.pack('<II', len(binc), GLB_BIN) + binc)
