#!/usr/bin/env python3
"""Generate the volskin glTF 2.0 test characters into testdata/.

Usage:  python3 scripts/dev/make_testdata.py [OUTDIR]
        python3 scripts/dev/make_testdata.py --check [--against DIR]

Python 3 standard library only; the code is the package scripts/dev/testdata_gen/
(see its __init__.py).  Writes, deterministically:
  testdata/elbow.gltf + elbow.bin   collapsing-elbow cylinder (external buffer)
  testdata/twist.glb                candy-wrapper twist, same cylinder (GLB)
  testdata/creature.gltf            3 primitives, 2 closed + 1 open (data URIs)
  testdata/features/*.gltf          one small file per loader feature
  testdata/bad/*                    malformed files, one defect each
  testdata/README.md                every file's layout and known answers

--check regenerates into a temporary folder and compares every file, both
ways, with testdata/ (or DIR): exit 0 identical, 1 different (one line per
missing / extra / different file), 2 when the check could not run.
"""

import os
import sys

sys.dont_write_bytecode = True  # keep the source tree clean when ctest runs this
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from testdata_gen.cli import main  # noqa: E402

if __name__ == '__main__':
    sys.exit(main())
