// glTF 2.0 in, the tinygltf side: parse a .gltf/.glb (with our own diagnosis of
// what tinygltf refuses), then validate and convert the model to a Character.
#pragma once

#include <string>

#include "volskin/gltf.h"

#include "volskin/character.h"

namespace tinygltf {
class Model;
}

namespace volskin {

/// Parses a .gltf (external .bin or data: URIs) or .glb file. Throws InputError
/// naming the file when it cannot be read or parsed.
void read_gltf_model(const std::string& path, tinygltf::Model& model);

/// The same from bytes already in memory; `path` names them in messages and
/// locates external buffers (relative to its folder).
void read_gltf_model_from_memory(const std::string& bytes, const std::string& path, tinygltf::Model& model);

/// Validates `model` and converts it to a Character (its `document` left
/// empty). `path` is used in messages. Throws InputError naming the file, the
/// glTF field and the problem.
Character character_from_model(const tinygltf::Model& model, const std::string& path, const LoadLimits& limits = {});

}  // namespace volskin
