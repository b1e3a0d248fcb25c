"""bad/: malformed files, one defect each -- variants of one valid template (a
skinned unit cube with a data-URI buffer), broken by editing the document or
patching single elements in the buffer -- and their README table."""

import os
import struct

from .docfmt import md_table
from .geometry import CUBE_IDX, CUBE_NRM, CUBE_POS
from .gltf_consts import COMP_FMT, ELEMENT_ARRAY_BUFFER, NCOMP, USHORT
from .gltf_writer import Builder, data_uri, dumps, write_gltf
from .rigging import add_channel_anim, add_mesh, skinned_attrs
from .vecmath import mat_identity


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
    """(buffer index, byte offset) of component comp of element elem of accessor ai."""
    a = b.doc['accessors'][ai]
    v = b.doc['bufferViews'][a['bufferView']]
    fmt = '<' + COMP_FMT[a['componentType']] * NCOMP[a['type']]
    stride = v.get('byteStride', struct.calcsize(fmt))
    return v['buffer'], v['byteOffset'] + a.get('byteOffset', 0) + elem * stride + comp * struct.calcsize(
        '<' + COMP_FMT[a['componentType']])


def patch(b, ai, elem, comp, value):
    """Overwrite one component in the builder's buffer, packed as the accessor's component type."""
    buf, off = elem_offset(b, ai, elem, comp)
    ct = b.doc['accessors'][ai]['componentType']
    struct.pack_into('<' + COMP_FMT[ct], b.bins[buf], off, value)


# What gltf-validator 2.0.0-dev.3.10 reported for each bad file (observed, static).
BAD_VALIDATOR = {
    'syntax.gltf': 'INVALID_JSON',
    'missing_bin.gltf': 'IO_ERROR',
    'short_bin.gltf': 'BUFFER_BYTE_LENGTH_MISMATCH',
    'accessor_range.gltf': 'ACCESSOR_TOO_LONG',
    'view_range.gltf': 'BUFFER_VIEW_TOO_LONG',
    'count_mismatch.gltf': 'MESH_PRIMITIVE_UNEQUAL_ACCESSOR_COUNT',
    'index_range.gltf': 'ACCESSOR_INDEX_OOB',
    'joint_range.gltf': ('ACCESSOR_JOINTS_INDEX_OOB (+ WEIGHTS_NON_NORMALIZED: the out-of-range joint\'s weight '
                         'is not counted)'),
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


class BadFiles:
    """Writes bad/ files and collects their README rows (file, defect, expected substring)."""

    def __init__(self, run):
        self.run = run
        self.rows = []

    def note(self, name, defect, expect):
        self.rows.append((name, defect, expect))

    def add(self, name, defect, expect, b=None, raw=None):
        """Write bad/name from the raw bytes, or as a .gltf from builder b (data-URI buffer)."""
        self.note(name, defect, expect)
        what = 'bad: ' + (defect if len(defect) <= 75 else defect[:72] + '...')
        if raw is not None:
            self.run.write('bad/' + name, raw, what)
        else:
            write_gltf(self.run, b, 'bad/' + name, what)


def _container_defects(bad):
    """JSON syntax, missing and short external buffer."""
    run = bad.run
    # JSON syntax error: the comma after "version" is removed (line 3 of the file).
    b = bad_template()
    bins = b.padded_bins()
    b.doc['buffers'] = [{'uri': data_uri(bins[0]), 'byteLength': len(bins[0])}]
    text = dumps(b.doc)
    assert '"version": "2.0",\n' in text
    text = text.replace('"version": "2.0",\n', '"version": "2.0"\n', 1)
    bad.add('syntax.gltf', 'JSON syntax error: missing comma after "version": "2.0" (end of line 3)', '`JSON` '
            '(case-insensitive; ideally with line 4 / byte offset)', raw=text.encode())

    b = bad_template()
    stale = run.path(os.path.join('bad', 'missing_bin.bin'))
    if os.path.exists(stale):
        os.remove(stale)
    write_gltf(run, b, 'bad/missing_bin.gltf', 'external buffer file does not exist', bin_names=['missing_bin.bin'],
               bin_cut='skip')
    bad.note('missing_bin.gltf', 'buffers[0].uri = "missing_bin.bin", which does not exist', '`buffers[0]`')

    b = bad_template()
    write_gltf(run, b, 'bad/short_bin.gltf', 'external buffer shorter than byteLength', bin_names=['short_bin.bin'],
               bin_cut=16)
    full = b.doc['buffers'][0]['byteLength']
    bad.note('short_bin.gltf + short_bin.bin', 'buffers[0].byteLength = %d but short_bin.bin has %d bytes'
             % (full, full - 16), '`buffers[0]`')


def _range_defects(bad):
    """Offsets, lengths, counts and indices out of range."""
    b = bad_template()
    b.doc['accessors'][0]['byteOffset'] = 12
    bad.add('accessor_range.gltf', 'accessors[0] (POSITION) byteOffset 12: 12 + 8*12 = 108 > '
            'bufferViews[0].byteLength 96', '`accessors[0]`', b)

    b = bad_template()
    b.doc['bufferViews'][7]['byteLength'] += 64
    bad.add('view_range.gltf', 'bufferViews[7] (animation output) byteLength +64 runs past the end of buffers[0]',
            '`bufferViews[7]`', b)

    b = bad_template()
    b.doc['accessors'][2]['count'] = 7
    bad.add('count_mismatch.gltf', 'JOINTS_0 (accessors[2]) count 7 but POSITION count 8',
            '`meshes[0].primitives[0]` (ideally also naming JOINTS_0)', b)

    b = bad_template()
    patch(b, 4, 5, 0, 8)
    bad.add('index_range.gltf', 'indices (accessors[4]) element 5 = 8, but the primitive has 8 vertices (0..7)',
            '`meshes[0].primitives[0].indices`', b)

    b = bad_template()
    patch(b, 2, 3, 0, 1)
    bad.add('joint_range.gltf', 'JOINTS_0 (accessors[2]) vertex 3 = [1,0,0,0] with weight 1, but skins[0] has 1 joint',
            '`JOINTS_0` (e.g. "meshes[0].primitives[0].attributes.JOINTS_0 ... skins[0]")', b)


def _value_defects(bad):
    """Non-finite or invalid values, empty skin, bad animation keys, node cycle."""
    b = bad_template()
    patch(b, 0, 5, 0, float('nan'))
    bad.add('nan_position.gltf', 'POSITION (accessors[0]) vertex 5 x = NaN', '`accessors[0]`', b)

    b = bad_template()
    patch(b, 3, 2, 0, float('inf'))
    bad.add('inf_weight.gltf', 'WEIGHTS_0 (accessors[3]) vertex 2 component 0 = +Infinity', '`accessors[3]`', b)

    b = bad_template()
    patch(b, 5, 0, 12, float('nan'))
    bad.add('nan_ibm.gltf', 'inverse bind matrix (accessors[5]) element 12 (translation x) = NaN', '`accessors[5]`', b)

    b = bad_template()
    for c in range(16):
        patch(b, 5, 0, c, 0.0)
    bad.add('singular_ibm.gltf', 'inverse bind matrix 0 (accessors[5]) is all zeros (not invertible, not affine)',
            '`skins[0].inverseBindMatrices`', b)

    b = bad_template()
    b.doc['skins'][0]['joints'] = []
    del b.doc['skins'][0]['inverseBindMatrices']
    bad.add('no_joints.gltf', 'skins[0].joints = [] (no inverseBindMatrices either; accessors[5] left unused)',
            '`skins[0].joints`', b)

    b = bad_template()
    patch(b, 6, 1, 0, 1.0)
    patch(b, 6, 2, 0, 0.5)
    bad.add('times_order.gltf', 'animation input (accessors[6]) = [0, 1, 0.5], not strictly increasing (min/max still '
            '[0]/[1])', '`animations[0].samplers[0].input`', b)

    b = bad_template()
    b.doc['accessors'][7]['count'] = 2
    bad.add('output_length.gltf', 'LINEAR sampler with 3 input keys but output (accessors[7]) count 2',
            '`animations[0].samplers[0].output`', b)

    b = bad_template()
    b.doc['nodes'][1]['children'] = [2]
    b.doc['nodes'].append({'name': 'k', 'children': [1]})
    bad.add('cycle.gltf', 'nodes[1] `j` has child 2, nodes[2] `k` has child 1 (cycle 1 -> 2 -> 1)',
            '`nodes[1]` or `nodes[2]` (either; ideally with the word "cycle")', b)


def _policy_defects(bad):
    """Valid or nearly valid glTF that volskin refuses, a huge count, a truncated GLB."""
    b = bad_template()
    b.doc['extensionsUsed'] = ['KHR_draco_mesh_compression']
    b.doc['extensionsRequired'] = ['KHR_draco_mesh_compression']
    bad.add('draco.gltf', 'extensionsRequired ["KHR_draco_mesh_compression"] (data itself is plain)',
            '`KHR_draco_mesh_compression`', b)

    b = bad_template()
    b.doc['extensionsUsed'] = ['KHR_mesh_quantization']
    b.doc['extensionsRequired'] = ['KHR_mesh_quantization']
    bad.add('quantized.gltf', 'extensionsRequired ["KHR_mesh_quantization"] (data itself is plain float)',
            '`KHR_mesh_quantization`', b)

    b = bad_template()
    b.doc['meshes'][0]['primitives'][0]['mode'] = 1
    bad.add('lines.gltf', 'meshes[0].primitives[0].mode = 1 (LINES); only 4 (TRIANGLES) is supported',
            '`meshes[0].primitives[0].mode`', b)

    b = bad_template(skin=False)
    bad.add('no_skin.gltf', 'no skins, no JOINTS_0/WEIGHTS_0; node 0 has a mesh but no skin (nothing to skin; '
            'accessors: 0 POSITION, 1 NORMAL, 2 indices, 3/4 animation)',
            '`skin` (case-insensitive, e.g. "no skinned mesh")', b)

    b = bad_template()
    del b.doc['meshes'][0]['primitives'][0]['attributes']['WEIGHTS_0']
    bad.add('no_weights.gltf', 'skinned primitive has JOINTS_0 but no WEIGHTS_0 (accessors[3] left unused)',
            '`WEIGHTS_0` (e.g. "meshes[0].primitives[0].attributes: WEIGHTS_0 missing")', b)

    b = bad_template()
    b.doc['accessors'][0]['count'] = 2147483648
    bad.add('huge_count.gltf', 'accessors[0] (POSITION) count 2147483648 in a 3.6 KB file; note 2147483648 * 12 '
            '= 2^32 * 6 wraps to 0 in 32-bit arithmetic, so the range check must use 64-bit sizes; must not allocate',
            '`accessors[0]`', b)

    with open(bad.run.path('twist.glb'), 'rb') as fh:
        head = fh.read(100)
    bad.add('truncated.glb', 'first 100 bytes of twist.glb (header length says %d bytes)'
            % struct.unpack_from('<I', head, 8)[0], '`GLB` (case-insensitive, e.g. "truncated GLB")', raw=head)


def make_bad(run):
    """Write every bad/ file (needs twist.glb already written) and the README section."""
    bad = BadFiles(run)
    _container_defects(bad)
    _range_defects(bad)
    _value_defects(bad)
    _policy_defects(bad)
    lines = ['Every file is a minimal variant of one valid template -- a skinned unit cube (data-URI buffer) -- '
             'broken in exactly one way. Template layout: nodes 0 `cube` (mesh 0, skin 0), 1 `j` (joint); scene '
             '[0, 1]; accessors 0 POSITION, 1 NORMAL, 2 JOINTS_0 (UNSIGNED_BYTE), 3 WEIGHTS_0 (FLOAT), 4 indices '
             '(UNSIGNED_SHORT, 36), 5 inverse bind matrices (1 MAT4), 6 animation input [0, 0.5, 1], 7 animation '
             'output (3 VEC3); bufferView i belongs to accessor i; animations[0] `move` translates `j`. '
             '`short_bin` and `missing_bin` use an external buffer file instead of a data URI; `truncated.glb` is '
             'cut from twist.glb. The expected error substring is what a loader test should look for in the '
             'error message (the glTF field path of the offending object).', '']
    lines += md_table(('file', 'defect', 'expected error substring', 'glTF-Validator (observed)'),
                      [('`%s`' % f, d, e, BAD_VALIDATOR[f.split(' ')[0]]) for f, d, e in bad.rows])
    lines += ['', 'Files marked "valid glTF" are well-formed per the glTF spec and are rejected by volskin policy '
              '(unsupported required extension, non-triangle mode, nothing to skin); the validator codes in the '
              'last column that follow from the single defect (e.g. NODE_LOOP implies SCENE_NON_ROOT_NODE) are '
              'listed for completeness.']
    run.section('bad/', lines)
