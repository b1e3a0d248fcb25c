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

struct ObjFile {
  std::string name, bytes;
};

struct ObjMaterials {
  std::string mtllib;                        // the .mtl file's name, "" when there are no materials
  std::vector<std::string> usemtl;           // per Character primitive: its material's name, or ""
  std::vector<ObjFile> files;                // materials.mtl and the textures it names
};

/// materials.mtl and the textures its materials use
/// (texture_<image>.<png|jpg|webp|ktx2>) for the materials of `ch`'s
/// primitives, in memory: the sink writes them with its first frame, once the
/// bake holds the folder. A character without its input document, or whose
/// primitives use no material, gets none. An image that cannot be read is left
/// out of its material with a note in `warnings`.
ObjMaterials make_obj_materials(const Character& ch, std::vector<std::string>& warnings);

/// The file extension of an image of MIME type `mime` (png, jpg, webp, ktx2; bin).
const char* image_extension(const std::string& mime);

/// Writes `m.files` into `dir`. Throws OutputError when it cannot.
void write_obj_material_files(const ObjMaterials& m, const std::string& dir);

}  // namespace volskin
