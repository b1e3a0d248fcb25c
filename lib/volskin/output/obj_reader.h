// A small, strict OBJ reader for what volskin writes (v, vt, vn, f; o, g,
// usemtl, mtllib and the other statements are skipped), used by the tests and
// by diffs of bake folders.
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

/// Parses OBJ `text`; `path` names it in messages. Polygons with more than
/// three corners are fanned. Throws InputError naming the file and line on
/// anything it cannot read: an unknown statement or a control character (not
/// an OBJ file), a number that is not finite or not followed by white space
/// ("1.2.3", "nan", "1e999"), too few or too many numbers, a face index out of
/// range (vertex, texture or normal).
ObjMesh parse_obj(const std::string& text, const std::string& path);

/// parse_obj of the file at `path`.
ObjMesh read_obj(const std::string& path);

}  // namespace volskin
