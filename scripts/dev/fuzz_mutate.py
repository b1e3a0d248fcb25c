#!/usr/bin/env python3
"""Structure-aware mutation fuzzer for the volskin command line (Python 3 standard library only).

Each case takes a seed character (testdata/ and ../shared/assets), applies one or more mutations that
know glTF's structure (JSON field replacements, accessor / bufferView / sparse / TRS / animation-key /
uri edits, binary buffer edits, GLB chunk and byte flips), runs `volskin bake` (format cycling
obj/glb/rig/none) and sometimes `volskin info`, and checks what every run must satisfy:

  * the exit code is 0 or 2 (130 only after a signal we sent), no death by a signal, no timeout;
  * on exit 2 the message names the input file (path or basename) and is short (< --max-message);
  * on exit 0 the outputs parse back (OBJ v lines: 3 finite numbers; glb: a valid container whose
    JSON parses with no NaN/Infinity and whose float accessors are finite; volume.csv: the right
    header, no nan/inf text, one row per frame file);
  * no temporary file (".*.tmp*") is left in the output folder (except after kill -9);
  * on exit 2 or 130 no frame file is left after a gap (a partial bake is a prefix), and on exit 2
    none at all unless it was a write failure;
  * the input files are unchanged (hash before and after).

Besides the mutation cases there are signal cases (SIGTERM / SIGINT after a random delay, including
during loading; kill -9), a concurrency case (two bakes into one folder), write-failure cases
(RLIMIT_FSIZE, a stand-in for a full disk), resource cases (non-regular inputs, a huge file, small
files that explode), `volskin diff` cases (malformed OBJ / CSV / glb frames), and farm cases: a plan's
manifest tampered with, a chunk file damaged before the merge, a merged VAT folder tampered with before
`diff` (exit 0 or 2, never 75 for these; nothing written outside the farm; a refused merge moves nothing).

A case is a pure function of (--seed, case index), so `--seed S --case I` replays one case.
Failures are saved under OUT/failures/<class>/ with the command line and the reason.

  scripts/dev/fuzz_mutate.py [--cases N] [--seconds S] [--seed S] [--jobs J] [--volskin PATH] [--out DIR]
  scripts/dev/fuzz_mutate.py --seed S --case I [--only KIND] --keep   # replay one case, keep its folder
  scripts/dev/fuzz_mutate.py --replay tests/fuzz_cases                # the committed reproducers
CI (.ci/run, a few minutes on 2 cores): the reproducers, then
  scripts/dev/fuzz_mutate.py --cases 300 --seconds 240 --jobs 2 --no-diff --seed "${VOLSKIN_FUZZ_SEED:-ci}"
Exit code: 0 no failure, 1 failures found, 2 trouble (no volskin, no seeds, bad arguments).

The fuzzer itself is the package scripts/dev/fuzz/ (its __init__ lists the modules); this file is its
entry point.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from fuzz.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main(__doc__))
