// Reading baked frames back (OBJ or static glb), for diffs and checks; each
// format's descriptor names its reader (formats/frame_files.h dispatches).
#pragma once

#include <string>
#include <vector>

#include "output/obj_reader.h"

namespace volskin {

class GltfDocument;

/// Reads one .obj frame (read_obj). Refuses, with InputError naming the file,
/// a volskin OBJ frame (first line "# volskin frame ...") that is cut short:
/// one that does not end with a newline, has no faces or fewer `vn` than `v`
/// lines. (read_frame, formats/frame_files.h, picks the reader by extension.)
ObjMesh read_obj_frame(const std::string& path);

/// Every mesh primitive of the document's nodes (read_static_mesh). With
/// `texcoord1`, also appends every primitive's TEXCOORD_1 (2 per vertex;
/// InputError when one has none).
ObjMesh frame_from_document(const GltfDocument& doc, std::vector<double>* texcoord1 = nullptr);

/// The .glb/.gltf part of read_frame: frame_from_document of the file.
ObjMesh read_gltf_mesh(const std::string& path, std::vector<double>* texcoord1 = nullptr);

/// Throws InputError naming `path` unless it is a regular file (or a link to
/// one): folders, FIFOs and devices such as /dev/zero are refused unread.
void require_regular_file(const std::string& path);

/// Signed volume of the closed components of a frame mesh, after welding
/// exactly coincident positions; NaN when it has no closed component.
double frame_volume(const ObjMesh& mesh);

}  // namespace volskin
