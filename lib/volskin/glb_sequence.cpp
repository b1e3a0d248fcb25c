#include "volskin/glb_sequence.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "volskin/gltf_images.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "GLB is little-endian and frames are patched with the floats as they are in memory");

namespace volskin {
namespace {

using json = nlohmann::json;

// Room for any float written as the shortest double that equals it exactly
// ("-1.1754943508222875e-38" is 23 characters): the validator compares the
// bounds with the float32 data, so they are printed exactly, not rounded.
constexpr size_t kSlotWidth = 24;
const std::string kSlotToken = "volskin-bound-slot";

constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;

void align4(std::string& bin) { bin.resize((bin.size() + 3) & ~size_t(3), '\0'); }

void write_slot(char* at, float v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, double(v));
  const size_t n = size_t(r.ptr - text);
  std::memcpy(at, text, n);
  std::memset(at + n, ' ', kSlotWidth - n);
}

bool ends_with(const std::string& s, const char* suffix) {
  const size_t n = std::strlen(suffix);
  return s.size() > n && s.compare(s.size() - n, n, suffix) == 0;
}

// tinygltf knows every material field and keeps extensions and extras, so it
// serialises the appearance; image sources are filled in by the caller.
json serialize_appearance(const tinygltf::Model& input) {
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
  return json::parse(out.str());
}

// Calls f(info) for every textureInfo under `j`. By glTF convention those are
// the members named "...Texture" (baseColorTexture, normalTexture and those of
// the KHR_materials_* extensions) holding an integer "index". f returns false
// to drop the reference.
template <class F>
void for_each_texture_info(json& j, F& f) {
  if (j.is_array()) {
    for (auto& e : j) for_each_texture_info(e, f);
    return;
  }
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end();) {
    if (it.key() == "extras") {
      ++it;
      continue;
    }
    const bool info = ends_with(it.key(), "Texture") && it->is_object() && it->contains("index") &&
                      (*it)["index"].is_number_integer();
    if (info && !f(it.key(), *it)) {
      it = j.erase(it);
      continue;
    }
    if (!info) for_each_texture_info(*it, f);
    ++it;
  }
}

// Image indices a texture uses: its "source" and the "source" of each of its
// extensions (KHR_texture_basisu, EXT_texture_webp, ...).
std::vector<json*> image_references(json& texture) {
  std::vector<json*> refs;
  if (texture.contains("source") && texture["source"].is_number_integer()) refs.push_back(&texture["source"]);
  if (texture.contains("extensions") && texture["extensions"].is_object())
    for (auto& ext : texture["extensions"])
      if (ext.is_object() && ext.contains("source") && ext["source"].is_number_integer())
        refs.push_back(&ext["source"]);
  return refs;
}

void collect_extensions(const json& j, std::set<std::string>& names) {
  if (j.is_array()) {
    for (const auto& e : j) collect_extensions(e, names);
    return;
  }
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "extras") continue;
    if (it.key() == "extensions" && it->is_object())
      for (auto e = it->begin(); e != it->end(); ++e) names.insert(e.key());
    collect_extensions(*it, names);
  }
}

// First-use numbering of the objects carried over.
struct Renumber {
  std::map<int, int> to_new;
  std::vector<int> order;  // old indices by new index
  int operator()(int old) {
    auto it = to_new.find(old);
    if (it != to_new.end()) return it->second;
    to_new[old] = int(order.size());
    order.push_back(old);
    return int(order.size()) - 1;
  }
};

// Materials, textures, samplers and images of the written primitives, as JSON
// arrays, with the image bytes appended to `bin` (one bufferView each).
struct Appearance {
  std::map<int, int> material_index;  // input material -> written material
  json materials = json::array(), textures = json::array(), samplers = json::array(), images = json::array();
};

Appearance carry_appearance(const tinygltf::Model& input, const std::set<int>& used_materials,
                            const std::string& input_path, std::string& bin, json& views,
                            std::vector<std::string>& warnings) {
  Appearance out;
  if (used_materials.empty()) return out;
  json all = serialize_appearance(input);
  ImageReader reader(input, input_path);

  std::map<int, ImageBytes> image_bytes;
  std::map<int, std::string> image_problem;
  auto image_ok = [&](int i) {
    if (image_bytes.count(i)) return true;
    if (image_problem.count(i)) return false;
    ImageBytes b;
    std::string problem;
    if (i < 0 || !reader.read(size_t(i), b, problem)) {
      image_problem[i] = i < 0 ? "no such image" : problem;
      return false;
    }
    if (b.mime_type.empty()) {
      image_problem[i] = "unknown image format";
      return false;
    }
    image_bytes[i] = std::move(b);
    return true;
  };
  auto texture_ok = [&](int t, std::string& why) {
    if (t < 0 || size_t(t) >= input.textures.size() || !all["textures"].is_array()) {
      why = "texture " + std::to_string(t) + " does not exist";
      return false;
    }
    json& tj = all["textures"][size_t(t)];
    for (json* ref : image_references(tj)) {
      const int i = ref->get<int>();
      if (!image_ok(i)) {
        why = "image " + std::to_string(i) + ": " + image_problem[i];
        return false;
      }
    }
    return true;
  };

  Renumber textures, samplers, images;
  for (int m : used_materials) {
    out.material_index[m] = int(out.materials.size());
    json mj = all["materials"][size_t(m)];
    auto visit = [&](const std::string& key, json& info) {
      const int t = info["index"].get<int>();
      const std::string where = "materials[" + std::to_string(m) + "]." + key;
      if (info.value("texCoord", 0) != 0) {
        warnings.push_back("glb frames: " + where + " left out: it uses TEXCOORD_" +
                           std::to_string(info.value("texCoord", 0)) + ", only TEXCOORD_0 is written");
        return false;
      }
      std::string why;
      if (!texture_ok(t, why)) {
        warnings.push_back("glb frames: " + where + " left out: " + why);
        return false;
      }
      info["index"] = textures(t);
      return true;
    };
    for_each_texture_info(mj, visit);
    out.materials.push_back(std::move(mj));
  }
  for (int t : textures.order) {
    json tj = all["textures"][size_t(t)];
    if (tj.contains("sampler") && tj["sampler"].is_number_integer()) {
      const int s = tj["sampler"].get<int>();
      if (s >= 0 && size_t(s) < input.samplers.size()) tj["sampler"] = samplers(s);
      else tj.erase("sampler");
    }
    for (json* ref : image_references(tj)) *ref = images(ref->get<int>());
    out.textures.push_back(std::move(tj));
  }
  for (int s : samplers.order) out.samplers.push_back(all["samplers"][size_t(s)]);
  for (int i : images.order) {
    const ImageBytes& b = image_bytes.at(i);
    align4(bin);
    views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", b.bytes.size()}});
    bin += b.bytes;
    json ij = all["images"][size_t(i)];
    ij["bufferView"] = views.size() - 1;
    ij["mimeType"] = b.mime_type;
    out.images.push_back(std::move(ij));
  }
  return out;
}

int index_type(uint32_t vertex_count) {
  // The largest value of each type is the primitive-restart value, which
  // glTF 2.0 forbids in index data.
  if (vertex_count <= 255) return kUnsignedByte;
  if (vertex_count <= 65535) return kUnsignedShort;
  return kUnsignedInt;
}

}  // namespace

void round_to_float32(const double* in, size_t count, double* out) {
  for (size_t i = 0; i < count; ++i) out[i] = double(float(in[i]));
}

GlbSequenceWriter::GlbSequenceWriter(const tinygltf::Model& input, const Character& ch,
                                     const std::string& input_path)
    : vertex_count_(ch.vertex_count()) {
  const uint32_t n = vertex_count_;
  std::string bin;
  json views = json::array(), accessors = json::array(), primitives = json::array();
  // Vertex views are shared by the primitives' accessors, which the spec
  // allows only with an explicit byteStride.
  auto add_view = [&](size_t length, int target, int stride = 0) {
    align4(bin);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", length}};
    if (target) v["target"] = target;
    if (stride) v["byteStride"] = stride;
    views.push_back(std::move(v));
    bin.resize(bin.size() + length, '\0');
    return int(views.size()) - 1;
  };

  // Primitives with something to draw (glTF accessors need count >= 1).
  std::vector<size_t> written;
  uint32_t uv_count = 0;
  for (size_t r = 0; r < ch.primitives.size(); ++r) {
    const PrimitiveRange& p = ch.primitives[r];
    if (p.vertex_count == 0 || p.triangle_count == 0) continue;
    written.push_back(r);
    if (p.has_uv) uv_count += p.vertex_count;
  }

  // Frame data first; its offsets in the template are fixed from here on.
  const int position_view = add_view(size_t(n) * 12, kArrayBuffer, 12);
  const size_t positions_in_bin = bin.size() - size_t(n) * 12;
  const int normal_view = add_view(size_t(n) * 12, kArrayBuffer, 12);
  const size_t normals_in_bin = bin.size() - size_t(n) * 12;
  int uv_view = -1;
  size_t uv_in_bin = 0;
  if (uv_count) {
    uv_view = add_view(size_t(uv_count) * 8, kArrayBuffer, 8);
    uv_in_bin = bin.size() - size_t(uv_count) * 8;
  }

  std::set<int> used_materials;
  for (size_t r : written) {
    const PrimitiveRange& p = ch.primitives[r];
    const int m = input.meshes.at(size_t(p.mesh)).primitives.at(size_t(p.primitive)).material;
    if (m >= 0 && size_t(m) < input.materials.size()) used_materials.insert(m);
  }

  const json slot3 = json::array({kSlotToken, kSlotToken, kSlotToken});
  uint32_t uv_at = 0;
  for (size_t r : written) {
    const PrimitiveRange& p = ch.primitives[r];
    json attributes;
    attributes["POSITION"] = accessors.size();
    accessors.push_back({{"bufferView", position_view}, {"byteOffset", size_t(p.first_vertex) * 12},
                         {"componentType", kFloat}, {"count", p.vertex_count}, {"type", "VEC3"},
                         {"max", slot3}, {"min", slot3}});
    attributes["NORMAL"] = accessors.size();
    accessors.push_back({{"bufferView", normal_view}, {"byteOffset", size_t(p.first_vertex) * 12},
                         {"componentType", kFloat}, {"count", p.vertex_count}, {"type", "VEC3"}});
    if (p.has_uv) {
      attributes["TEXCOORD_0"] = accessors.size();
      accessors.push_back({{"bufferView", uv_view}, {"byteOffset", size_t(uv_at) * 8},
                           {"componentType", kFloat}, {"count", p.vertex_count}, {"type", "VEC2"}});
      std::memcpy(&bin[uv_in_bin + size_t(uv_at) * 8], ch.uvs.data() + size_t(p.first_vertex) * 2,
                  size_t(p.vertex_count) * 8);
      uv_at += p.vertex_count;
    }
    const int type = index_type(p.vertex_count);
    const size_t width = type == kUnsignedByte ? 1 : type == kUnsignedShort ? 2 : 4;
    const size_t count = size_t(p.triangle_count) * 3;
    const int view = add_view(count * width, kElementArrayBuffer);
    char* dst = &bin[bin.size() - count * width];
    const uint32_t* tri = ch.triangles.data() + size_t(p.first_triangle) * 3;
    for (size_t i = 0; i < count; ++i) {
      const uint32_t local = tri[i] - p.first_vertex;
      if (width == 1) dst[i] = char(uint8_t(local));
      else if (width == 2) {
        const uint16_t v = uint16_t(local);
        std::memcpy(dst + i * 2, &v, 2);
      } else std::memcpy(dst + i * 4, &local, 4);
    }
    json prim = {{"attributes", attributes}, {"indices", accessors.size()}};
    accessors.push_back({{"bufferView", view}, {"componentType", type}, {"count", count}, {"type", "SCALAR"}});
    const int m = input.meshes[size_t(p.mesh)].primitives[size_t(p.primitive)].material;
    if (used_materials.count(m)) prim["material"] = m;  // renumbered below
    primitives.push_back(std::move(prim));
    Bounds b;
    b.first_vertex = p.first_vertex;
    b.vertex_count = p.vertex_count;
    bounds_.push_back(b);
  }

  Appearance look = carry_appearance(input, used_materials, input_path, bin, views, warnings_);
  for (auto& prim : primitives)
    if (prim.contains("material")) prim["material"] = look.material_index.at(prim["material"].get<int>());
  align4(bin);

  json doc;
  // "accessors" sorts first among the members (nlohmann keeps keys sorted) and
  // holds no input text, so the first slot tokens in the dump are the bounds.
  doc["accessors"] = std::move(accessors);
  doc["asset"] = {{"version", "2.0"}, {"generator", "volskin"}};
  if (!input.asset.copyright.empty()) doc["asset"]["copyright"] = input.asset.copyright;
  doc["bufferViews"] = std::move(views);
  doc["buffers"] = json::array({{{"byteLength", bin.size()}}});
  std::string name = std::filesystem::path(ch.source).stem().string();
  if (name.empty()) name = "volskin frame";
  doc["meshes"] = json::array({{{"name", name}, {"primitives", std::move(primitives)}}});
  doc["nodes"] = json::array({{{"name", name}, {"mesh", 0}}});
  doc["scene"] = 0;
  doc["scenes"] = json::array({{{"nodes", json::array({0})}}});
  if (!look.materials.empty()) doc["materials"] = std::move(look.materials);
  if (!look.textures.empty()) doc["textures"] = std::move(look.textures);
  if (!look.samplers.empty()) doc["samplers"] = std::move(look.samplers);
  if (!look.images.empty()) doc["images"] = std::move(look.images);
  std::set<std::string> extensions;
  for (const char* key : {"materials", "textures", "samplers", "images"})
    if (doc.contains(key)) collect_extensions(doc[key], extensions);
  if (!extensions.empty()) {
    doc["extensionsUsed"] = json::array();
    for (const auto& e : extensions) {
      doc["extensionsUsed"].push_back(e);
      for (const auto& r : input.extensionsRequired)
        if (r == e) doc["extensionsRequired"].push_back(e);
    }
  }

  // Replace the slot tokens by fixed-width fields, in order: per primitive
  // the POSITION accessor's "max" (sorts before "min"), then its "min".
  const std::string dumped = doc.dump();
  const std::string token = "\"" + kSlotToken + "\"";
  std::string text;
  text.reserve(dumped.size() + bounds_.size() * 6 * kSlotWidth);
  std::vector<size_t> slots;
  size_t from = 0;
  for (size_t s = 0; s < bounds_.size() * 6; ++s) {
    const size_t at = dumped.find(token, from);
    text.append(dumped, from, at - from);
    slots.push_back(text.size());
    text.append(kSlotWidth, ' ');
    from = at + token.size();
  }
  text.append(dumped, from, std::string::npos);
  while (text.size() % 4) text += ' ';
  for (size_t b = 0; b < bounds_.size(); ++b)
    for (size_t c = 0; c < 3; ++c) {
      bounds_[b].max_slot[c] = 20 + slots[b * 6 + c];
      bounds_[b].min_slot[c] = 20 + slots[b * 6 + 3 + c];
    }

  auto put32 = [](std::string& s, uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
  template_.reserve(28 + text.size() + bin.size());
  template_ += "glTF";
  put32(template_, 2);
  put32(template_, uint32_t(28 + text.size() + bin.size()));
  put32(template_, uint32_t(text.size()));
  put32(template_, 0x4E4F534Au);  // JSON
  template_ += text;
  put32(template_, uint32_t(bin.size()));
  put32(template_, 0x004E4942u);  // BIN
  const size_t bin_at = template_.size();
  template_ += bin;
  positions_at_ = bin_at + positions_in_bin;
  normals_at_ = bin_at + normals_in_bin;
  // Until format() fills them: zero positions with matching (zero) bounds.
  for (size_t b = 0; b < bounds_.size(); ++b)
    for (int c = 0; c < 3; ++c) {
      write_slot(&template_[bounds_[b].max_slot[c]], 0.0f);
      write_slot(&template_[bounds_[b].min_slot[c]], 0.0f);
    }
}

void GlbSequenceWriter::format(const double* positions, const double* normals, std::string& out) const {
  out.assign(template_);
  char* pos = &out[positions_at_];
  char* nrm = &out[normals_at_];
  for (uint32_t v = 0; v < vertex_count_; ++v) {
    const double* p = positions + size_t(v) * 3;
    const float fp[3] = {float(p[0]), float(p[1]), float(p[2])};
    std::memcpy(pos + size_t(v) * 12, fp, 12);
    const double* q = normals + size_t(v) * 3;
    float fn[3] = {float(q[0]), float(q[1]), float(q[2])};
    const double l2 = double(fn[0]) * fn[0] + double(fn[1]) * fn[1] + double(fn[2]) * fn[2];
    if (!(std::abs(l2 - 1) <= 2e-4)) {
      const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      if (l > 0 && std::isfinite(l)) {
        for (int c = 0; c < 3; ++c) fn[c] = float(q[c] / l);
      } else {
        fn[0] = 0, fn[1] = 0, fn[2] = 1;
      }
    }
    std::memcpy(nrm + size_t(v) * 12, fn, 12);
  }
  for (const Bounds& b : bounds_) {
    float lo[3], hi[3];
    for (int c = 0; c < 3; ++c) lo[c] = hi[c] = float(positions[size_t(b.first_vertex) * 3 + size_t(c)]);
    for (uint32_t v = b.first_vertex; v < b.first_vertex + b.vertex_count; ++v)
      for (int c = 0; c < 3; ++c) {
        const float x = float(positions[size_t(v) * 3 + size_t(c)]);
        lo[c] = std::min(lo[c], x);
        hi[c] = std::max(hi[c], x);
      }
    for (int c = 0; c < 3; ++c) {
      write_slot(&out[b.max_slot[c]], hi[c]);
      write_slot(&out[b.min_slot[c]], lo[c]);
    }
  }
}

}  // namespace volskin
