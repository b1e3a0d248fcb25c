"""Generator of the volskin glTF 2.0 test characters (testdata/); Python 3
standard library only.  Entry point: scripts/dev/make_testdata.py (cli.main).

The output is fully deterministic: running it twice produces byte-identical
files (fixed JSON key order, Python's shortest round-trip float repr, float32
values rounded once with struct).  After writing each file it is read back
with an independent mini reader, animation / morph targets / linear blend
skinning are evaluated in double precision, the hand-derived closed-form
answers are asserted and the computed numbers go into testdata/README.md, so
the document cannot drift from the data.

Conventions: Y up, metres, right-handed, counter-clockwise front faces with
outward normals, so closed meshes have positive signed volume
V = 1/6 * sum(p1 . (p2 x p3)).  Quaternions are [x, y, z, w].

Modules, bottom up:
  gltf_consts   component types, targets, per-type sizes
  vecmath       float32 rounding, vectors, quaternions, 4x4 matrices
  gltf_writer   deterministic JSON, Builder (buffers, views, accessors), .gltf / .glb output
  reader        the independent read-back (JSON / GLB, sparse, strided, normalized)
  oracle        animation sampling, node globals, LBS + morphs, topology, volume, check()
  geometry      orientation, grids, cylinder, cube, tetrahedron, UV sphere, byte weights
  rigging       mesh / skinned-attribute / animation / inverse-bind helpers on a Builder
  docfmt        README number formats, markdown tables, per-file listings
  fixtures/     elbow + twist, creature, features/* (one module per topic)
  bad_files     the malformed files (template + one defect each)
  readme        README.md head and assembly
  run           output folder, progress log, collected README sections
  generate      one full generation;  check: --check;  cli: arguments
"""
