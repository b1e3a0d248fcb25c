// Wavefront OBJ frames: world-space glTF coordinates (Y up, no axis change),
// vertices in glTF order, shortest round-trip coordinates so that a reader gets
// back exactly the doubles volskin computed (and measured).
#pragma once

#include <string>

#include "volskin/character.h"

namespace volskin {

class ObjWriter {
public:
  /// Precomputes what every frame shares: the `vt` lines (TEXCOORD_0, with v
  /// flipped to OBJ's bottom-left origin) and the `f` lines.
  explicit ObjWriter(const Character& ch);

  /// Formats one frame into `buffer` (reused between frames).
  /// `positions`, `normals`: 3 doubles per vertex.
  void format(const double* positions, const double* normals, const std::string& header,
              std::string& buffer) const;

private:
  uint32_t vertex_count_ = 0;
  std::string shared_;  // vt and f lines
};

}  // namespace volskin
