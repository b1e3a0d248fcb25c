// Reading a vertex animation texture bake (--format vat) back the way the
// README tells an engine to: vat.json for the layout, mesh.glb for the rest
// positions, the lookup UVs (TEXCOORD_1) and the triangles, positions.exr for
// the texels. Used by `volskin diff` and the tests.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "output/obj_reader.h"
#include "formats/vat/vat_layout.h"

namespace volskin {

class ExrRowReader;

/// An opened VAT folder. Frames are read one band at a time.
struct VatBake {
  std::string dir;
  VatLayout layout;               // from vat.json, checked against positions.exr
  VatEncoding encoding = VatEncoding::Offset;
  ExrPrecision precision = ExrPrecision::Half;
  std::vector<float> rest;        // mesh.glb POSITION, 3 per vertex, in mesh.glb's order
  std::vector<float> lookup_uv;   // mesh.glb TEXCOORD_1, 2 per vertex
  std::vector<uint32_t> triangles;  // mesh.glb's, into those vertices
  std::string positions_path;     // positions.exr (as vat.json names it)
  std::shared_ptr<ExrRowReader> positions;  // that file, open
  std::string normals_path;       // normals.exr when vat.json names one, else empty
  std::shared_ptr<ExrRowReader> normals;    // that file, open, checked as positions.exr is
};

/// True when `dir` is a folder holding vat.json.
bool is_vat_folder(const std::string& dir);

/// Reads `dir`/vat.json and mesh.glb and opens positions.exr. Throws
/// InputError naming the file and the field when one is missing or they
/// disagree: an unknown format, encoding or precision; a layout other than
/// make_vat_layout's for that vertex count; a texture whose size, channels
/// or type are not what vat.json says; a mesh without TEXCOORD_1 or whose
/// lookup UVs fall outside frame 0's band.
VatBake open_vat_bake(const std::string& dir);

/// Frame `k` (< layout.frames) as an engine reconstructs it: for each vertex
/// of mesh.glb the texel (int(u * W), int(v * H) + k * R) of its TEXCOORD_1
/// (u, v), then rest + texel.rgb added in float32 (offset encoding) or
/// texel.rgb (absolute). Positions as doubles of those floats, mesh.glb's
/// triangles; with normals.exr, each vertex's normal from the same texel
/// (ObjMesh::normals, 3 per vertex). Reads only frame k's rows. Throws
/// InputError for a damaged file, a looked-up texel with A = 0 (no vertex
/// stored there) or a normal that is not finite.
ObjMesh read_vat_frame(const VatBake& bake, size_t k);

/// Frame k's normals (bake.normals open) into out.normals, 3 per vertex of mesh.glb.
void read_vat_normals(const VatBake& bake, size_t k, ObjMesh& out);

}  // namespace volskin
