// `volskin info`: a description of a character as volskin sees it, as text,
// as a few summary lines, or as JSON (the same content, machine-readable).
#pragma once

#include <string>

#include "volskin/character.h"
#include "volskin/topology.h"

namespace volskin {

enum class InfoFormat {
  Text,     // every mesh, primitive, animation and component, line by line
  Summary,  // a few lines: counts, clips, parts, extent
  Json,     // the content of Text as one JSON object (keys: file, skinned_nodes, vertices,
            // welded_vertices, triangles, influences_per_vertex, skins, animations, components,
            // closed_components, rest_volume, exact, degenerate_triangles, extent, warnings)
};

/// Meshes and primitives, vertex and triangle counts, skins, animations (key
/// range, channels, interpolations), welded components (closed or open and
/// why) with their rest volumes (exact, by CGAL, when `exact`), the extent
/// (bounding box of the rest pose, skinned, in world space: what the frames
/// show, so a diff tolerance can be picked from its diagonal) and the loader's
/// warnings.
std::string describe(const Character& ch, const Topology& topo, bool exact, InfoFormat format = InfoFormat::Text);

}  // namespace volskin
