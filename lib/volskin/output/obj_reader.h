// A small OBJ reader for what volskin writes (v, vt, vn, triangular f), used by
// the tests and by diffs of bake folders.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace volskin {

struct ObjMesh {
  std::vector<double> positions;   // 3 per vertex
  std::vector<double> normals;     // 3 per vn
  std::vector<double> uvs;         // 2 per vt
  std::vector<uint32_t> triangles; // 3 per face, 0-based position indices
};

/// Parses `path`. Polygons with more than three corners are fanned. Throws
/// InputError naming the file and line on anything it cannot read.
ObjMesh read_obj(const std::string& path);

}  // namespace volskin
