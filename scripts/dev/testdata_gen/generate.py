"""One full generation into a folder: valid files, bad files, README."""

import os

from .bad_files import make_bad
from .fixtures import make_all
from .readme import write_readme
from .run import Run


def generate(outdir, log=None):
    """Write every test file and README.md into outdir (created if needed).

    Each file is read back and its closed-form answers asserted as it is
    written, so this raises AssertionError when the data or the oracle is
    wrong.  log: a text stream for one line per file, or None."""
    run = Run(outdir, log)
    os.makedirs(os.path.join(outdir, 'features'), exist_ok=True)
    os.makedirs(os.path.join(outdir, 'bad'), exist_ok=True)
    make_all(run)
    make_bad(run)  # truncated.glb is cut from twist.glb, written above
    write_readme(run)
    return run
