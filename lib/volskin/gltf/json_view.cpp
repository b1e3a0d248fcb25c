#include "gltf/json_view.h"

#include <sstream>

#include "gltf/model.h"

namespace volskin {

nlohmann::json json_of_value(const tinygltf::Value& v) {
  switch (v.Type()) {
    case tinygltf::BOOL_TYPE: return v.Get<bool>();
    case tinygltf::INT_TYPE: return v.Get<int>();
    case tinygltf::REAL_TYPE: return v.Get<double>();
    case tinygltf::STRING_TYPE: return v.Get<std::string>();
    case tinygltf::ARRAY_TYPE: {
      nlohmann::json a = nlohmann::json::array();
      for (const tinygltf::Value& e : v.Get<tinygltf::Value::Array>()) a.push_back(json_of_value(e));
      return a;
    }
    case tinygltf::OBJECT_TYPE: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& [key, e] : v.Get<tinygltf::Value::Object>()) o[key] = json_of_value(e);
      return o;
    }
    default: return nullptr;  // null (binary values never come from a file's JSON)
  }
}

tinygltf::Value value_of_json(const nlohmann::json& j) {
  if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
  if (j.is_number_integer()) return tinygltf::Value(j.get<int>());
  if (j.is_number_float()) return tinygltf::Value(j.get<double>());
  if (j.is_string()) return tinygltf::Value(j.get<std::string>());
  if (j.is_array()) {
    tinygltf::Value::Array a;
    for (const nlohmann::json& e : j) a.push_back(value_of_json(e));
    return tinygltf::Value(std::move(a));
  }
  if (j.is_object()) {
    tinygltf::Value::Object o;
    for (const auto& [key, e] : j.items()) o[key] = value_of_json(e);
    return tinygltf::Value(std::move(o));
  }
  return tinygltf::Value();
}

// The parser knows every material field and keeps extensions and extras, so
// it serialises the appearance.
nlohmann::json appearance_json(const GltfDocument& doc) {
  const tinygltf::Model& input = model_of(doc);
  tinygltf::Model mini;
  mini.asset.version = "2.0";
  mini.materials = input.materials;
  mini.textures = input.textures;
  mini.samplers = input.samplers;
  for (const auto& src : input.images) {
    tinygltf::Image image;
    image.name = src.name;
    image.extras = src.extras;
    image.extensions = src.extensions;
    image.bufferView = 0;  // a bufferView keeps tinygltf from encoding pixels
    image.mimeType = "image/png";
    mini.images.push_back(std::move(image));
  }
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  writer.WriteGltfSceneToStream(&mini, out, false, false);
  return nlohmann::json::parse(out.str());
}

nlohmann::json asset_extras(const GltfDocument& doc) { return json_of_value(model_of(doc).asset.extras); }

nlohmann::json asset_extras(const DocumentEdit& edit) { return json_of_value(edit.impl().m.asset.extras); }

void set_asset_extras(DocumentEdit& edit, const nlohmann::json& extras) {
  edit.impl().m.asset.extras = value_of_json(extras);
}

nlohmann::json mesh_extras(const DocumentEdit& edit, int mesh) {
  return json_of_value(edit.impl().m.meshes[size_t(mesh)].extras);
}

void set_mesh_extras(DocumentEdit& edit, int mesh, const nlohmann::json& extras) {
  edit.impl().m.meshes[size_t(mesh)].extras = value_of_json(extras);
}

}  // namespace volskin
