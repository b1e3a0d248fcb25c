"""Builder helpers shared by the fixtures: meshes, skinned vertex attributes,
animation channels and bind-pose inverse bind matrices."""

from .gltf_consts import ARRAY_BUFFER, FLOAT, UBYTE
from .oracle import global_matrices
from .vecmath import f32, mat_inverse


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
