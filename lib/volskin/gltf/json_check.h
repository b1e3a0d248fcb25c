// The glTF document checked by volskin before tinygltf parses it: the
// properties tinygltf requires or dereferences, with their types, so that a
// file tinygltf would refuse (or half-read: it drops a primitive or a channel
// it cannot parse and carries on) is refused here with the field path, e.g.
// "accessors[3].count: must be an integer of at least 1 (got -4)".
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace volskin {

/// Checks the structure of `doc`, the JSON of `path`: the root, `asset`, every
/// top-level array and what tinygltf reads from its elements (buffers,
/// bufferViews, accessors and their sparse blocks, meshes and primitives,
/// nodes, scenes, skins, animations, images, textures, materials, samplers,
/// cameras, lights): required properties present, indices non-negative
/// integers that fit an int, counts and lengths positive integers, number
/// arrays of the right length. Throws InputError naming the field.
void check_gltf_structure(const std::string& path, const nlohmann::json& doc);

}  // namespace volskin
