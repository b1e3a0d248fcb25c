// glTF 2.0 in, the tinygltf side: parse a .gltf/.glb (with our own diagnosis of
// what tinygltf refuses), then validate and convert the model to a Character.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "volskin/gltf.h"

#include "volskin/character.h"

namespace tinygltf {
class Model;
}

namespace volskin {

class GltfDocument;

/// Parses a .gltf or .glb file (read_gltf_model) into a document that names
/// it. Throws InputError naming the file.
std::shared_ptr<GltfDocument> read_gltf_document(const std::string& path);

/// character_from_model of the document's model, with its path in messages
/// (its `document` left empty).
Character character_from_document(const GltfDocument& doc, const LoadLimits& limits = {});

/// Parses a .gltf (external .bin or data: URIs) or .glb file. Throws InputError
/// naming the file when it cannot be read or parsed. `image_uris`, when given,
/// gets per image its uri as the file spells it ("" for none) from volskin's
/// own parse: tinygltf keeps no data: URI, and nothing need parse the file again for them.
void read_gltf_model(const std::string& path, tinygltf::Model& model, std::vector<std::string>* image_uris = nullptr);

/// The same from bytes already in memory; `path` names them in messages and
/// locates external buffers (relative to its folder).
void read_gltf_model_from_memory(const std::string& bytes, const std::string& path, tinygltf::Model& model,
                                 std::vector<std::string>* image_uris = nullptr);

/// Validates `model` and converts it to a Character (its `document` left
/// empty). `path` is used in messages. Throws InputError naming the file, the
/// glTF field and the problem.
Character character_from_model(const tinygltf::Model& model, const std::string& path, const LoadLimits& limits = {});

}  // namespace volskin
