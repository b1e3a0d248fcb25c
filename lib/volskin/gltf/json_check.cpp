#include "gltf/json_check.h"

#include <climits>

#include "gltf/json_parse.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

using json = nlohmann::json;

std::string kind(const json& v) {
  if (v.is_number_integer() || v.is_number_unsigned()) return "the integer " + v.dump();
  if (v.is_number_float()) return "the number " + v.dump();
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  if (v.is_boolean()) return "a boolean";
  return "null";
}

// The checks of one document. Each `check_*` takes an element that is an
// object and its path; a member is checked only when present unless it is
// required.
class StructureCheck {
public:
  StructureCheck(const std::string& file, const json& root) : file_(file), root_(root) {}
  void run();

private:
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file_, field, problem);
  }
  const json* member(const json& o, const char* key, const std::string& p, bool required) const {
    const auto it = o.find(key);
    if (it != o.end()) return &*it;
    if (required) fail(json_path_key(p, key), "is missing (required)");
    return nullptr;
  }
  size_t size_of(const char* array) const {
    const auto it = root_.find(array);
    return it != root_.end() && it->is_array() ? it->size() : 0;
  }

  void index_value(const json& v, const std::string& p, const char* array) const;
  void index(const json& o, const std::string& p, const char* key, const char* array, bool required) const;
  void indices(const json& o, const std::string& p, const char* key, const char* array, bool required) const;
  uint64_t positive(const json& o, const std::string& p, const char* key, bool required, uint64_t min) const;
  void numbers(const json& o, const std::string& p, const char* key, size_t length) const;
  void string(const json& o, const std::string& p, const char* key, bool required) const;
  const json* object(const json& o, const std::string& p, const char* key, bool required) const;
  template <class F>
  void each_object(const json& array, const std::string& p, F check) const;
  template <class F>
  void top_level(const char* array, F check) const;

  void check_accessor(const json& a, const std::string& p) const;
  void check_sparse(const json& s, const std::string& p) const;
  void check_primitive(const json& prim, const std::string& p) const;
  void check_node(const json& n, const std::string& p) const;
  void check_animation(const json& a, const std::string& p) const;
  void check_image(const json& img, const std::string& p) const;
  void check_material(const json& m, const std::string& p) const;
  void check_camera(const json& c, const std::string& p) const;
  void check_lights() const;

  const std::string& file_;
  const json& root_;
};

// An index: an integer in [0, INT_MAX] (tinygltf stores ints and would wrap
// 2^32 to 0), below the array's size when `array` is given.
void StructureCheck::index_value(const json& v, const std::string& p, const char* array) const {
  if (!v.is_number_integer() && !v.is_number_unsigned())
    fail(p, "must be an index (an integer from 0), got " + kind(v));
  if (v.is_number_integer() && !v.is_number_unsigned() && v.get<int64_t>() < 0)
    fail(p, "must be an index (an integer from 0), got " + v.dump());
  const uint64_t i = v.get<uint64_t>();
  if (i > uint64_t(INT_MAX)) fail(p, "index " + v.dump() + " is beyond any glTF array");
  if (array && i >= size_of(array))
    fail(p, std::string(array) + "[" + std::to_string(i) + "] does not exist (" + std::to_string(size_of(array)) +
                " " + array + ")");
}

void StructureCheck::index(const json& o, const std::string& p, const char* key, const char* array,
                           bool required) const {
  if (const json* v = member(o, key, p, required)) index_value(*v, json_path_key(p, key), array);
}

void StructureCheck::indices(const json& o, const std::string& p, const char* key, const char* array,
                             bool required) const {
  const json* v = member(o, key, p, required);
  if (!v) return;
  const std::string f = json_path_key(p, key);
  if (!v->is_array()) fail(f, "must be an array of indices, got " + kind(*v));
  for (size_t i = 0; i < v->size(); ++i) index_value((*v)[i], json_path_index(f, i), array);
}

uint64_t StructureCheck::positive(const json& o, const std::string& p, const char* key, bool required,
                                  uint64_t min) const {
  const json* v = member(o, key, p, required);
  if (!v) return 0;
  if (!v->is_number_unsigned() || v->get<uint64_t>() < min)
    fail(json_path_key(p, key), "must be an integer of at least " + std::to_string(min) + ", got " +
                                    (v->is_number() ? v->dump() : kind(*v)));
  return v->get<uint64_t>();
}

void StructureCheck::numbers(const json& o, const std::string& p, const char* key, size_t length) const {
  const json* v = member(o, key, p, false);
  if (!v) return;
  const std::string f = json_path_key(p, key);
  if (!v->is_array() || (length && v->size() != length))
    fail(f, "must be an array of " + (length ? std::to_string(length) + " " : std::string()) + "numbers, got " +
                (v->is_array() ? std::to_string(v->size()) + " elements" : kind(*v)));
  for (size_t i = 0; i < v->size(); ++i)
    if (!(*v)[i].is_number()) fail(json_path_index(f, i), "must be a number, got " + kind((*v)[i]));
}

void StructureCheck::string(const json& o, const std::string& p, const char* key, bool required) const {
  const json* v = member(o, key, p, required);
  if (v && !v->is_string()) fail(json_path_key(p, key), "must be a string, got " + kind(*v));
}

const json* StructureCheck::object(const json& o, const std::string& p, const char* key, bool required) const {
  const json* v = member(o, key, p, required);
  if (v && !v->is_object()) fail(json_path_key(p, key), "must be an object, got " + kind(*v));
  return v;
}

template <class F>
void StructureCheck::each_object(const json& array, const std::string& p, F check) const {
  if (!array.is_array()) fail(p, "must be an array, got " + kind(array));
  for (size_t i = 0; i < array.size(); ++i) {
    const std::string e = json_path_index(p, i);
    if (!array[i].is_object()) fail(e, "must be an object, got " + kind(array[i]));
    check(array[i], e);
  }
}

template <class F>
void StructureCheck::top_level(const char* array, F check) const {
  const auto it = root_.find(array);
  if (it != root_.end()) each_object(*it, array, check);
}

void StructureCheck::check_sparse(const json& s, const std::string& p) const {
  // tinygltf keeps these in ints.
  if (positive(s, p, "count", true, 1) > uint64_t(INT_MAX)) fail(json_path_key(p, "count"), "is too large");
  const json& ind = *object(s, p, "indices", true);
  const std::string ip = json_path_key(p, "indices");
  index(ind, ip, "bufferView", "bufferViews", true);
  positive(ind, ip, "componentType", true, 0);
  if (positive(ind, ip, "byteOffset", false, 0) > uint64_t(INT_MAX)) fail(ip + ".byteOffset", "is too large");
  const json& val = *object(s, p, "values", true);
  const std::string vp = json_path_key(p, "values");
  index(val, vp, "bufferView", "bufferViews", true);
  if (positive(val, vp, "byteOffset", false, 0) > uint64_t(INT_MAX)) fail(vp + ".byteOffset", "is too large");
}

void StructureCheck::check_accessor(const json& a, const std::string& p) const {
  index(a, p, "bufferView", "bufferViews", false);
  positive(a, p, "byteOffset", false, 0);
  const uint64_t type = positive(a, p, "componentType", true, 0);
  if (type < 5120 || type > 5126 || type == 5124)
    fail(p + ".componentType", "must be 5120, 5121, 5122, 5123, 5125 or 5126, got " + std::to_string(type));
  positive(a, p, "count", true, 1);
  string(a, p, "type", true);
  static const char* types[] = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
  const std::string t = a["type"].get<std::string>();
  bool known = false;
  for (const char* name : types) known |= t == name;
  if (!known) fail(p + ".type", "must be SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4, got '" + t + "'");
  if (const json* s = object(a, p, "sparse", false)) check_sparse(*s, p + ".sparse");
}

void StructureCheck::check_primitive(const json& prim, const std::string& p) const {
  const json& attributes = *object(prim, p, "attributes", true);
  for (auto it = attributes.begin(); it != attributes.end(); ++it)
    index_value(it.value(), json_path_key(p + ".attributes", it.key()), "accessors");
  index(prim, p, "indices", "accessors", false);
  if (prim.contains("indices")) {
    // tinygltf refuses an indices accessor without a buffer view.
    const json& acc = root_["accessors"][prim["indices"].get<size_t>()];
    if (!acc.contains("bufferView"))
      fail(p + ".indices", "accessors[" + prim["indices"].dump() + "] has no bufferView (indices need one)");
  }
  index(prim, p, "material", "materials", false);
  if (const json* mode = member(prim, "mode", p, false); mode && !mode->is_number_integer())
    fail(p + ".mode", "must be an integer, got " + kind(*mode));
  if (const json* targets = member(prim, "targets", p, false))
    each_object(*targets, p + ".targets", [&](const json& t, const std::string& tp) {
      for (auto it = t.begin(); it != t.end(); ++it) index_value(it.value(), json_path_key(tp, it.key()), "accessors");
    });
}

void StructureCheck::check_node(const json& n, const std::string& p) const {
  index(n, p, "mesh", "meshes", false);
  index(n, p, "skin", "skins", false);
  index(n, p, "camera", "cameras", false);
  indices(n, p, "children", "nodes", false);
  numbers(n, p, "matrix", 16);
  numbers(n, p, "translation", 3);
  numbers(n, p, "rotation", 4);
  numbers(n, p, "scale", 3);
  numbers(n, p, "weights", 0);
}

void StructureCheck::check_animation(const json& a, const std::string& p) const {
  const json* samplers = member(a, "samplers", p, true);
  each_object(*samplers, p + ".samplers", [&](const json& s, const std::string& sp) {
    index(s, sp, "input", "accessors", true);
    index(s, sp, "output", "accessors", true);
    string(s, sp, "interpolation", false);
  });
  each_object(*member(a, "channels", p, true), p + ".channels", [&](const json& c, const std::string& cp) {
    index_value(*member(c, "sampler", cp, true), cp + ".sampler", nullptr);
    if (c["sampler"].get<uint64_t>() >= samplers->size())
      fail(cp + ".sampler", "sampler " + c["sampler"].dump() + " does not exist (" +
                                std::to_string(samplers->size()) + " samplers)");
    const json& target = *object(c, cp, "target", true);
    index(target, cp + ".target", "node", "nodes", false);
    string(target, cp + ".target", "path", true);
  });
}

void StructureCheck::check_image(const json& img, const std::string& p) const {
  const bool view = img.contains("bufferView"), uri = img.contains("uri");
  if (view == uri) fail(p, view ? "has both a bufferView and a uri (one only)" : "has neither a bufferView nor a uri");
  string(img, p, "uri", false);
  string(img, p, "mimeType", false);
  index(img, p, "bufferView", "bufferViews", false);
  if (!view) return;
  // tinygltf hands the loader a pointer into the buffer at the view's offset.
  const json& bv = root_["bufferViews"][img["bufferView"].get<size_t>()];
  const json& buffer = root_["buffers"][bv["buffer"].get<size_t>()];
  const uint64_t offset = bv.value("byteOffset", uint64_t(0)), length = bv["byteLength"].get<uint64_t>();
  if (offset > buffer["byteLength"].get<uint64_t>() || length > buffer["byteLength"].get<uint64_t>() - offset)
    fail(p + ".bufferView", "bufferViews[" + img["bufferView"].dump() + "] runs past the end of its buffer");
}

void StructureCheck::check_material(const json& m, const std::string& p) const {
  auto texture = [&](const json& o, const std::string& op, const char* key) {
    if (const json* t = object(o, op, key, false)) index(*t, json_path_key(op, key), "index", "textures", true);
  };
  if (const json* pbr = object(m, p, "pbrMetallicRoughness", false)) {
    const std::string pp = p + ".pbrMetallicRoughness";
    numbers(*pbr, pp, "baseColorFactor", 4);
    texture(*pbr, pp, "baseColorTexture");
    texture(*pbr, pp, "metallicRoughnessTexture");
  }
  numbers(m, p, "emissiveFactor", 3);
  for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"}) texture(m, p, key);
}

void StructureCheck::check_camera(const json& c, const std::string& p) const {
  string(c, p, "type", true);
  const std::string type = c["type"].get<std::string>();
  if (type != "perspective" && type != "orthographic")
    fail(p + ".type", "must be 'perspective' or 'orthographic', got '" + type + "'");
  const json& o = *object(c, p, type.c_str(), true);
  const std::string op = p + "." + type;
  static const char* perspective[] = {"yfov", "znear"};
  static const char* orthographic[] = {"xmag", "ymag", "zfar", "znear"};
  const bool persp = type == "perspective";
  for (size_t i = 0; i < (persp ? 2u : 4u); ++i) {
    const char* key = persp ? perspective[i] : orthographic[i];
    if (!member(o, key, op, true)->is_number()) fail(json_path_key(op, key), "must be a number, got " + kind(o[key]));
  }
}

void StructureCheck::check_lights() const {
  const auto ext = root_.find("extensions");
  if (ext == root_.end() || !ext->is_object()) return;
  const auto lp = ext->find("KHR_lights_punctual");
  if (lp == ext->end() || !lp->is_object() || !lp->contains("lights") || !(*lp)["lights"].is_array()) return;
  each_object((*lp)["lights"], "extensions.KHR_lights_punctual.lights", [&](const json& l, const std::string& p) {
    string(l, p, "type", true);
    if (l["type"] == "spot") object(l, p, "spot", true);
  });
}

void StructureCheck::run() {
  if (!root_.is_object()) fail("JSON", "the document must be an object, got " + kind(root_));
  const json* asset = object(root_, "", "asset", true);
  string(*asset, "asset", "version", true);
  for (const char* list : {"extensionsUsed", "extensionsRequired"})
    if (const json* names = member(root_, list, "", false)) {
      if (!names->is_array()) fail(list, "must be an array of strings, got " + kind(*names));
      for (size_t i = 0; i < names->size(); ++i)
        if (!(*names)[i].is_string()) fail(json_path_index(list, i), "must be a string, got " + kind((*names)[i]));
    }
  index(root_, "", "scene", "scenes", false);
  top_level("buffers", [&](const json& b, const std::string& p) {
    positive(b, p, "byteLength", true, 1);
    string(b, p, "uri", false);
  });
  top_level("bufferViews", [&](const json& v, const std::string& p) {
    index(v, p, "buffer", "buffers", true);
    positive(v, p, "byteLength", true, 1);
    positive(v, p, "byteOffset", false, 0);
    if (v.contains("byteStride")) {
      const uint64_t stride = positive(v, p, "byteStride", false, 4);
      if (stride > 252 || stride % 4) fail(p + ".byteStride", "must be a multiple of 4 in [4, 252], got " + std::to_string(stride));
    }
  });
  top_level("accessors", [&](const json& a, const std::string& p) { check_accessor(a, p); });
  top_level("meshes", [&](const json& m, const std::string& p) {
    if (const json* prims = member(m, "primitives", p, false))
      each_object(*prims, p + ".primitives", [&](const json& prim, const std::string& pp) { check_primitive(prim, pp); });
    numbers(m, p, "weights", 0);
  });
  top_level("nodes", [&](const json& n, const std::string& p) { check_node(n, p); });
  top_level("scenes", [&](const json& s, const std::string& p) { indices(s, p, "nodes", "nodes", false); });
  top_level("skins", [&](const json& s, const std::string& p) {
    indices(s, p, "joints", "nodes", true);
    index(s, p, "skeleton", "nodes", false);
    index(s, p, "inverseBindMatrices", "accessors", false);
  });
  top_level("animations", [&](const json& a, const std::string& p) { check_animation(a, p); });
  top_level("images", [&](const json& img, const std::string& p) { check_image(img, p); });
  top_level("textures", [&](const json& t, const std::string& p) {
    index(t, p, "sampler", "samplers", false);
    index(t, p, "source", "images", false);
  });
  top_level("materials", [&](const json& m, const std::string& p) { check_material(m, p); });
  top_level("samplers", [](const json&, const std::string&) {});
  top_level("cameras", [&](const json& c, const std::string& p) { check_camera(c, p); });
  check_lights();
}

}  // namespace

void check_gltf_structure(const std::string& path, const nlohmann::json& doc) { StructureCheck(path, doc).run(); }

}  // namespace volskin
