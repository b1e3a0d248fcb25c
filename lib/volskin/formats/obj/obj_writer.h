// Wavefront OBJ frames: world-space glTF coordinates (Y up, no axis change),
// vertices in glTF order, shortest round-trip coordinates so that a reader gets
// back exactly the doubles volskin computed (and measured). Faces are grouped
// per node and primitive, with their materials (obj_materials.h).
#pragma once

#include <string>

#include "output/obj_materials.h"
#include "volskin/character.h"

namespace volskin {

class ObjWriter {
public:
  /// Precomputes what every frame shares: the `vt` lines (TEXCOORD_0, with v
  /// flipped to OBJ's bottom-left origin) and the `f` lines, grouped: `o` per
  /// skinned node, `g` (node_primitive_P) and `usemtl` (from `materials`) per
  /// primitive. Frames then start with `mtllib` when there are materials.
  explicit ObjWriter(const Character& ch, const ObjMaterials& materials = {});

  /// Formats one frame into `buffer` (reused between frames).
  /// `positions`, `normals`: 3 doubles per vertex.
  void format(const double* positions, const double* normals, const std::string& header,
              std::string& buffer) const;

private:
  void group_lines(const Character& ch, size_t primitive, const ObjMaterials& materials, int& instance);

  uint32_t vertex_count_ = 0;
  std::string mtllib_;
  std::string shared_;  // vt lines, then the grouped f lines
};

}  // namespace volskin
