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

/// The .glb/.gltf part of read_frame. With `texcoord1`, also appends every
/// primitive's TEXCOORD_1 (2 per vertex; InputError when one has none).
ObjMesh read_gltf_mesh(const std::string& path, std::vector<double>* texcoord1 = nullptr);

/// Signed volume of the closed components of a frame mesh, after welding
/// exactly coincident positions; NaN when it has no closed component.
double frame_volume(const ObjMesh& mesh);

}  // namespace volskin
