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
/// The most work a load builds, from the file's counts, before anything is
/// allocated: vertices skinned in all (every skinned node's mesh counted once
/// per node; LimitError "max_vertices"; 2^24 is far beyond a real character),
/// and, beyond kInstancingFloor of them, vertices skinned per vertex the file
/// holds (LimitError "max_instancing": a 140 KB file instancing a mesh 513
/// times asks for half a million vertices).
struct LoadLimits {
  uint64_t max_vertices = uint64_t(1) << 24;
  uint32_t max_instancing = 16;
};

/// Below this many skinned vertices in all, any instancing is cheap and
/// allowed (Khronos' RecursiveSkeletons: a 40-vertex mesh skinned 84 times).
constexpr uint64_t kInstancingFloor = 65536;

Character load_character(const std::string& path, const LoadLimits& limits = {});

/// The same from bytes already in memory; `path` names them in messages and
/// locates external buffers and images (relative to its folder).
Character load_character_from_memory(const std::string& bytes, const std::string& path,
                                    const LoadLimits& limits = {});

}  // namespace volskin
