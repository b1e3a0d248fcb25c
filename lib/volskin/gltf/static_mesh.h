// A static glTF (a baked glb frame, the VAT's mesh) read back as one mesh,
// for diffs and checks of volskin's own output.
#pragma once

#include <cstdint>
#include <vector>

namespace volskin {

class GltfDocument;

struct StaticMesh {
  std::vector<double> positions;    // 3 per vertex
  std::vector<uint32_t> triangles;  // 3 per triangle, indices into positions
  std::vector<double> texcoord1;    // 2 per vertex, with_texcoord1 only
};

/// Every mesh primitive of the document's nodes, in node order, positions
/// concatenated, as volskin's glb sequence writes them. With `with_texcoord1`,
/// also every primitive's TEXCOORD_1. Throws InputError naming the document's
/// file and the field (no POSITION, not TRIANGLES, an index out of range, no
/// TEXCOORD_1 when asked for).
StaticMesh read_static_mesh(const GltfDocument& doc, bool with_texcoord1);

}  // namespace volskin
