// `volskin info`: a readable description of a character as volskin sees it.
#pragma once

#include <string>

#include "volskin/character.h"
#include "volskin/topology.h"

namespace volskin {

/// Multi-line text: meshes and primitives, vertex and triangle counts, skins,
/// animations (key range, channels, interpolations), welded components (closed
/// or open and why) with their rest volumes (exact, by CGAL, when `exact`), and
/// the loader's warnings.
std::string describe(const Character& ch, const Topology& topo, bool exact);

}  // namespace volskin
