// Reading baked frames back (OBJ or static glb), for diffs and checks.
#pragma once

#include <string>
#include <vector>

#include "output/obj_reader.h"

namespace volskin {

/// Reads one baked frame: .obj (read_obj) or .glb/.gltf (every mesh primitive
/// of the default scene's nodes in node order, positions concatenated, as
/// volskin's glb sequence writes them). Throws InputError naming the file.
ObjMesh read_frame(const std::string& path);

/// Signed volume of the closed components of a frame mesh, after welding
/// exactly coincident positions; NaN when it has no closed component.
double frame_volume(const ObjMesh& mesh);

}  // namespace volskin
