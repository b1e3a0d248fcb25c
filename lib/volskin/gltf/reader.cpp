#include "gltf/reader.h"

#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "core/strings.h"
#include "gltf/character_builder.h"
#include "gltf/diagnose.h"
#include "gltf/document.h"
#include "volskin/gltf.h"

namespace volskin {
namespace {

// Images are not decoded: volskin only needs geometry. Keeping this a no-op also
// means a missing or corrupt texture never stops a bake.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// Required extensions that change nothing about positions, skinning or animation.
bool extension_is_harmless(const std::string& name) {
  static const char* prefixes[] = {"KHR_materials_", "KHR_texture_", "EXT_texture_",
                                   "KHR_lights_punctual", "KHR_xmp", "KHR_mesh_quantization"};
  for (const char* p : prefixes)
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

Character load(std::shared_ptr<GltfDocument> doc) {
  Character ch = character_from_model(doc->model, doc->path);
  ch.document = std::move(doc);
  return ch;
}

}  // namespace

void read_gltf_model(const std::string& path, tinygltf::Model& model) {
  read_gltf_model_from_memory(read_file(path), path, model);
}

void read_gltf_model_from_memory(const std::string& bytes, const std::string& path, tinygltf::Model& model) {
  if (bytes.size() > size_t(UINT32_MAX)) throw InputError(path, "", "files over 4 GiB are not supported");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  std::string json = bytes;
  if (binary) {
    check_glb_container(path, bytes);
    uint32_t json_length;
    std::memcpy(&json_length, bytes.data() + 12, 4);
    json = bytes.substr(20, json_length);
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  std::string err, warn;
  const std::string base = std::filesystem::path(path).parent_path().string();
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       unsigned(bytes.size()), base)
                         : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
  if (!ok) {
    explain_load_failure(path, json);
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(path, "", "cannot parse glTF: " + (err.empty() ? std::string("unknown error") : err));
  }
}

Character character_from_model(const tinygltf::Model& model, const std::string& path) {
  CharacterBuilder r{model, path, {}, {}};
  r.ch.source = path;
  for (size_t i = 0; i < model.extensionsRequired.size(); ++i)
    if (!extension_is_harmless(model.extensionsRequired[i]))
      r.fail(field_index("extensionsRequired", i), "required extension '" + model.extensionsRequired[i] +
                                               "' is not supported");
  for (const auto& m : model.meshes) r.ch.mesh_names.push_back(m.name);
  r.read_nodes();
  r.read_skins();
  r.read_instances();
  r.read_animations();
  return std::move(r.ch);
}

Character load_character_from_memory(const std::string& bytes, const std::string& path) {
  auto doc = std::make_shared<GltfDocument>();
  doc->path = path;
  read_gltf_model_from_memory(bytes, path, doc->model);
  return load(std::move(doc));
}

Character load_character(const std::string& path) {
  auto doc = std::make_shared<GltfDocument>();
  doc->path = path;
  read_gltf_model(path, doc->model);
  return load(std::move(doc));
}

}  // namespace volskin
