// glTF 2.0 in: load a rigged character from a .gltf (external .bin or data:
// URIs) or .glb file. The file is parsed, then every range, count, index,
// number and matrix that skinning needs is validated before anything is used.
#pragma once

#include <cstdint>
#include <string>

#include "volskin/character.h"

namespace volskin {

/// Loads `path`. The Character keeps the parsed file (Character::document) for
/// the writers that carry the input over (glb frames, rig). Throws InputError
/// naming the file, the glTF field and the problem, e.g.
/// "walk.gltf: skins[0].inverseBindMatrices[3]: is not invertible ...".
/// The most work a load builds: every skinned node's mesh counted once per
/// node, from the file's counts, before anything is allocated (LimitError
/// "max_vertices"). 2^24 is far beyond a real character.
struct LoadLimits {
  uint64_t max_vertices = uint64_t(1) << 24;
};

Character load_character(const std::string& path, const LoadLimits& limits = {});

/// The same from bytes already in memory; `path` names them in messages and
/// locates external buffers and images (relative to its folder).
Character load_character_from_memory(const std::string& bytes, const std::string& path,
                                    const LoadLimits& limits = {});

}  // namespace volskin
