// The materials of OBJ frames: one .mtl file per bake folder with each used
// glTF material's base colour (Kd, d) and base colour texture (map_Kd), the
// texture images written once as files beside it (a DCC needs a file path;
// embedded and data: URI images alike), so that an OBJ sequence opens with its
// materials. Only the base colour carries over: OBJ has no PBR.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"

namespace volskin {

struct ObjMaterials {
  std::string mtllib;                        // the .mtl file's name, "" when there are no materials
  std::vector<std::string> usemtl;           // per Character primitive: its material's name, or ""
};

/// Writes `dir`/materials.mtl and the textures its materials use
/// (texture_<image>.<png|jpg|webp|ktx2>) for the materials of `ch`'s
/// primitives. A character without its input document, or whose primitives use
/// no material, gets none. An image that cannot be read is left out of its
/// material with a note in `warnings`. Throws OutputError when it cannot write.
ObjMaterials write_obj_materials(const Character& ch, const std::string& dir, std::vector<std::string>& warnings);

}  // namespace volskin
