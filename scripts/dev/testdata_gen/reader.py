"""Minimal independent glTF reader, used to read every written file back.

It shares only the enum tables with the writer: the README's numbers and the
closed-form asserts are computed from what this reader finds in the files."""

import base64
import json
import os
import struct

from .gltf_consts import COMP_FMT, FLOAT, GLB_BIN, GLB_JSON, GLB_MAGIC, NCOMP, UBYTE, USHORT


def _glb_chunks(data):
    """(JSON chunk, BIN chunk or None) of a GLB v2 file."""
    _, version, length = struct.unpack_from('<4sII', data, 0)
    assert version == 2 and length == len(data)
    off, js, glb_bin = 12, None, None
    while off < length:
        clen, ctype = struct.unpack_from('<II', data, off)
        chunk = data[off + 8:off + 8 + clen]
        off += 8 + clen
        if ctype == GLB_JSON:
            js = chunk
        elif ctype == GLB_BIN:
            glb_bin = chunk
    return js, glb_bin


def _buffer_bytes(buf, glb_bin, folder):
    """The bytes of one glTF buffer: GLB BIN chunk, data URI or external file."""
    uri = buf.get('uri')
    if uri is None:
        raw = glb_bin
    elif uri.startswith('data:'):
        raw = base64.b64decode(uri.split(',', 1)[1])
    else:
        with open(os.path.join(folder, uri), 'rb') as fh:
            raw = fh.read()
    assert len(raw) >= buf['byteLength']
    return raw


class Asset:
    """Minimal glTF reader: JSON or GLB, external / data-URI / GLB buffers,
    strided, sparse and normalized accessors."""

    def __init__(self, path):
        """path: a .gltf or .glb file; external buffers are read next to it."""
        with open(path, 'rb') as fh:
            data = fh.read()
        glb_bin = None
        if data[:4] == GLB_MAGIC:
            js, glb_bin = _glb_chunks(data)
            self.doc = json.loads(js.decode('utf-8'))
        else:
            self.doc = json.loads(data.decode('utf-8'))
        self.bufs = [_buffer_bytes(buf, glb_bin, os.path.dirname(path)) for buf in self.doc['buffers']]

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
        """Accessor ai as a list of tuples (sparse applied; normalized -> [0, 1]; floats as double)."""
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
        """The primitive's triangles as index triples (0, 1, 2, ... when it has no indices)."""
        if 'indices' in prim:
            idx = [r[0] for r in self.read(prim['indices'])]
        else:
            idx = list(range(self.doc['accessors'][prim['attributes']['POSITION']]['count']))
        return [tuple(idx[i:i + 3]) for i in range(0, len(idx), 3)]
