// Parts of the document as nlohmann::json, for the writers outside gltf/: the
// extras they read and write (without the parser's value type) and the
// appearance the glb frames carry over. The extras conversion keeps every
// type the parser distinguishes (an integer stays an integer, 1.0 stays a
// real), so a value read and written back serialises to the same bytes.
#pragma once

#include <nlohmann/json.hpp>

namespace tinygltf {
class Value;
}

namespace volskin {

class DocumentEdit;
class GltfDocument;

/// The document's asset.extras (null when it has none).
nlohmann::json asset_extras(const GltfDocument& doc);

/// The edit's asset.extras and mesh.extras (null when none), and setting them.
nlohmann::json asset_extras(const DocumentEdit& edit);
void set_asset_extras(DocumentEdit& edit, const nlohmann::json& extras);
nlohmann::json mesh_extras(const DocumentEdit& edit, int mesh);
void set_mesh_extras(DocumentEdit& edit, int mesh, const nlohmann::json& extras);

/// The document's materials, textures, samplers and images as glTF JSON
/// (every field the parser knows, extensions and extras included); the images
/// with their name, extensions and extras only (no uri: the caller places
/// them), each `"bufferView": 0, "mimeType": "image/png"` as placeholders.
nlohmann::json appearance_json(const GltfDocument& doc);

/// Between the parser's values and JSON (gltf/ only).
nlohmann::json json_of_value(const tinygltf::Value& v);
tinygltf::Value value_of_json(const nlohmann::json& j);

}  // namespace volskin
