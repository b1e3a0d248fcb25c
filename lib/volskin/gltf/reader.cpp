#include "gltf/reader.h"

#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>

#include "core/file_util.h"
#include "core/strings.h"
#include "gltf/character_builder.h"
#include "gltf/diagnose.h"
#include "gltf/json_check.h"
#include "gltf/json_parse.h"
#include "gltf/model.h"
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

// tinygltf reads external buffers and images through these: a regular file of
// at most kMaxInputFileBytes, never a FIFO or device (check_sources has
// refused those with the field's name already; this also covers a file
// swapped in between).
bool file_exists(const std::string& path, void*) {
  uint64_t size;
  return input_file_problem(path, size).empty();
}

std::string expand_file_path(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  try {
    const std::string bytes = read_file(path);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    if (err) *err = e.problem();
    return false;
  }
}

bool refuse_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "volskin's loader writes nothing";
  return false;
}

// Per image, its uri as the file spells it ("" for none). The structure
// check has made `images` an array of objects when present.
std::vector<std::string> uris_of_images(const nlohmann::json& doc) {
  std::vector<std::string> uris;
  const auto images = doc.find("images");
  if (images == doc.end() || !images->is_array()) return uris;
  for (const auto& image : *images) {
    const auto uri = image.is_object() ? image.find("uri") : image.end();
    uris.push_back(image.is_object() && uri != image.end() && uri->is_string() ? uri->get<std::string>() : "");
  }
  return uris;
}

Character load(std::shared_ptr<GltfDocument> doc, const LoadLimits& limits) {
  Character ch = character_from_document(*doc, limits);
  ch.document = std::move(doc);
  return ch;
}

}  // namespace

void read_gltf_model(const std::string& path, tinygltf::Model& model, std::vector<std::string>* image_uris) {
  // A GLB is read up to the length its header declares, and refused before
  // anything else is read when that is more than the file holds (the rest may
  // be a gigabyte of something else).
  const std::string head = read_file_head(path, 12);
  uint64_t size = 0;
  if (head.size() == 12 && std::memcmp(head.data(), "glTF", 4) == 0 && input_file_problem(path, size).empty()) {
    check_glb_header(path, head, size);
    uint32_t length;
    std::memcpy(&length, head.data() + 8, 4);
    read_gltf_model_from_memory(read_file_head(path, length), path, model, image_uris);
    return;
  }
  read_gltf_model_from_memory(read_file(path), path, model, image_uris);
}

void read_gltf_model_from_memory(const std::string& bytes, const std::string& path, tinygltf::Model& model,
                                 std::vector<std::string>* image_uris) {
  if (bytes.size() > kMaxInputFileBytes)
    throw InputError(path, "", "is " + std::to_string(bytes.size()) + " bytes, more than volskin reads (2 GiB)");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  size_t json_at = 0, json_size = bytes.size(), bin_size = 0;
  if (binary) check_glb_container(path, bytes, json_at, json_size, bin_size);
  // Our own parse and checks first: tinygltf never sees a file it would crash
  // on (deep nesting), half-read (it drops what it cannot parse) or refuse
  // without naming the field.
  {
    const nlohmann::json doc = parse_gltf_json(path, bytes.data() + json_at, json_size);
    check_gltf_structure(path, doc);
    check_sources(path, doc, binary, bin_size);
    if (image_uris) *image_uris = uris_of_images(doc);
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  loader.SetFsCallbacks({file_exists, expand_file_path, read_whole_file, refuse_write, nullptr});
  std::string err, warn;
  const std::string base = std::filesystem::path(path).parent_path().string();
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                              unsigned(bytes.size()), base)
                : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) throw InputError(path, "", "cannot parse glTF: " + (err.empty() ? std::string("tinygltf gave no reason") : err));
}

Character character_from_model(const tinygltf::Model& model, const std::string& path, const LoadLimits& limits) {
  CharacterBuilder r{model, path, {}, {}, {}};
  r.max_vertices = limits.max_vertices;
  r.max_instancing = limits.max_instancing;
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

Character load_character_from_memory(const std::string& bytes, const std::string& path, const LoadLimits& limits) {
  auto doc = std::make_shared<GltfDocument>();
  doc->path = path;
  read_gltf_model_from_memory(bytes, path, model_of(*doc), &doc->impl().image_uris);
  return load(std::move(doc), limits);
}

Character load_character(const std::string& path, const LoadLimits& limits) {
  return load(read_gltf_document(path), limits);
}

std::shared_ptr<GltfDocument> read_gltf_document(const std::string& path) {
  auto doc = std::make_shared<GltfDocument>();
  doc->path = path;
  read_gltf_model(path, model_of(*doc), &doc->impl().image_uris);
  return doc;
}

Character character_from_document(const GltfDocument& doc, const LoadLimits& limits) {
  return character_from_model(model_of(doc), doc.path, limits);
}

}  // namespace volskin
