"""The structure-aware mutation fuzzer of the volskin command line, as a package (Python 3 standard
library only); scripts/dev/fuzz_mutate.py is its entry point and says what it checks.

  gltf_doc        GLB containers, the editable Doc (JSON tree, buffers, side files), accessor data
  mutations       the JSON and buffer-data mutators, their weights, and `mutate`
  byte_mutations  edits of the serialised bytes and of the GLB container
  runner          one command under the limits (memory, time, file size, a signal sent)
  checks          what the outputs must be (OBJ, glb, volume.csv, no temporary files, a prefix)
  case            a case (a pure function of seed and index) and the checks of every run; its kinds
                  in bake_cases, farm_cases and diff_cases
  failures        failure signatures and the reproducers saved under OUT/failures/
  replay          --replay: the committed reproducers of tests/fuzz_cases/
  cli             the options, the seeds, the driver and its summary
"""
import os

# The repository: scripts/dev/fuzz/__init__.py is four levels below it.
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
