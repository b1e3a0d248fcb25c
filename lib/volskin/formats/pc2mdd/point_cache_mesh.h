// The mesh a point cache applies to (--format pc2 / mdd): mesh.obj, the rest
// pose as one object, its vertices in glTF order (the Character's: skinned
// nodes in node order, then primitive by primitive), so that the cache's
// point i is the OBJ's vertex i. An OBJ importer drops vertices no face uses
// (Blender 3.4's does), so those are left out of both the mesh and the cache.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "output/obj_materials.h"
#include "volskin/character.h"

namespace volskin {

/// The vertices a triangle uses, in glTF order: the cache's points.
std::vector<uint32_t> point_cache_vertices(const Character& ch);

/// mesh.obj's text: `header` (comment lines), mtllib, `v` (the rest
/// positions of `vertices`), `vt`, and the faces grouped `g` + `usemtl` per
/// primitive with `s 1`; no `o` (one object, one cache) and no `vn` (a
/// deformed mesh's normals are the DCC's to recompute).
std::string point_cache_mesh_obj(const Character& ch, const std::vector<uint32_t>& vertices,
                                 const ObjMaterials& materials, const std::string& header);

}  // namespace volskin
