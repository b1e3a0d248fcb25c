"""--check: regenerate into a temporary folder and compare it, file by file and
in both directions, with a committed folder (normally testdata/)."""

import os
import tempfile
import traceback

from .generate import generate


def list_files(root):
    """Relative paths ('/'-separated) of every non-folder entry under root, sorted."""
    out = []
    for folder, dirs, files in os.walk(root):
        dirs.sort()
        rel = os.path.relpath(folder, root)
        for name in files:
            out.append(name if rel == '.' else '/'.join(rel.split(os.sep) + [name]))
    return sorted(out)


def _same_bytes(a, b):
    if os.path.getsize(a) != os.path.getsize(b):
        return False
    with open(a, 'rb') as fa, open(b, 'rb') as fb:
        return fa.read() == fb.read()


def compare_trees(generated, committed):
    """[(kind, relpath)] with kind 'missing' (generated, not committed),
    'extra' (committed, not generated) or 'differs'; [] when identical."""
    gen, com = set(list_files(generated)), set(list_files(committed))
    problems = [('missing', f) for f in sorted(gen - com)] + [('extra', f) for f in sorted(com - gen)]
    for f in sorted(gen & com):
        if not _same_bytes(os.path.join(generated, f), os.path.join(committed, f)):
            problems.append(('differs', f))
    return sorted(problems, key=lambda p: (p[1], p[0]))


DESCRIBE = {'missing': 'missing (generated but not in %s)', 'extra': 'extra (in %s but not generated)',
            'differs': 'differs (content not what the generator writes)'}


def run_check(committed, out, err):
    """Compare a fresh generation with committed; print one line per problem file.

    Returns 0 when identical, 1 when different, 2 when the check itself could
    not be done (no such folder, generation failed, unreadable file)."""
    if not os.path.isdir(committed):
        print('make_testdata.py --check: error: %s is not a folder' % committed, file=err)
        return 2
    try:
        with tempfile.TemporaryDirectory(prefix='volskin-testdata-') as tmp:
            generate(tmp)
            problems = compare_trees(tmp, committed)
    except Exception as e:  # any failure to generate or compare is trouble, not a difference
        traceback.print_exc(file=err)
        print('make_testdata.py --check: error: %s: %s' % (type(e).__name__, e), file=err)
        return 2
    where = os.path.basename(os.path.normpath(committed)) + '/'
    for kind, rel in problems:
        desc = DESCRIBE[kind] % where if '%s' in DESCRIBE[kind] else DESCRIBE[kind]
        print('%s: %s' % (rel, desc), file=out)
    if problems:
        print('%s differs from what scripts/dev/make_testdata.py generates in %d file(s); regenerate with '
              '`python3 scripts/dev/make_testdata.py` and commit the result' % (where, len(problems)), file=err)
        return 1
    return 0
