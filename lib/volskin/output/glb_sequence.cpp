#include "output/glb_sequence.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "gltf/codes.h"
#include "gltf/document.h"
#include "output/glb_builder.h"
#include "output/gltf_appearance.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

using json = nlohmann::json;

// Room for any float written as the shortest double that equals it exactly
// ("-1.1754943508222875e-38" is 23 characters): the validator compares the
// bounds with the float32 data, so they are printed exactly, not rounded.
constexpr size_t kSlotWidth = 24;
const std::string kSlotToken = "volskin-bound-slot";

using namespace gltf_code;

void write_slot(char* at, float v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, double(v));
  const size_t n = size_t(r.ptr - text);
  std::memcpy(at, text, n);
  std::memset(at + n, ' ', kSlotWidth - n);
}

int index_type(uint32_t vertex_count) {
  // The largest value of each type is the primitive-restart value, which
  // glTF 2.0 forbids in index data.
  if (vertex_count <= 255) return kUnsignedByte;
  if (vertex_count <= 65535) return kUnsignedShort;
  return kUnsignedInt;
}

json views_json(const GlbBuilder& b) {
  json views = json::array();
  for (const GlbBuilder::View& v : b.views()) {
    json o = {{"buffer", 0}, {"byteOffset", v.offset}, {"byteLength", v.length}};
    if (v.target) o["target"] = v.target;
    if (v.stride) o["byteStride"] = v.stride;
    views.push_back(std::move(o));
  }
  return views;
}

// The index view of primitive `p`: its triangles, local to its vertices, in
// the narrowest allowed type.
int add_indices(const Character& ch, const PrimitiveRange& p, GlbBuilder& b, int& type) {
  type = index_type(p.vertex_count);
  const size_t width = type == kUnsignedByte ? 1 : type == kUnsignedShort ? 2 : 4;
  const size_t count = size_t(p.triangle_count) * 3;
  const int view = b.add_view(nullptr, count * width, kElementArrayBuffer);
  char* dst = &b.bin()[b.views().back().offset];
  const uint32_t* tri = ch.triangles.data() + size_t(p.first_triangle) * 3;
  for (size_t i = 0; i < count; ++i) {
    const uint32_t local = tri[i] - p.first_vertex;
    if (width == 1) dst[i] = char(uint8_t(local));
    else if (width == 2) {
      const uint16_t v = uint16_t(local);
      std::memcpy(dst + i * 2, &v, 2);
    } else std::memcpy(dst + i * 4, &local, 4);
  }
  return view;
}

}  // namespace

void round_to_float32(const double* in, size_t count, double* out) {
  for (size_t i = 0; i < count; ++i) out[i] = double(float(in[i]));
}

// Primitives with something to draw (glTF accessors need count >= 1), and the
// materials they use.
struct GlbSequenceWriter::Json {
  json accessors = json::array(), primitives = json::array();
};

void GlbSequenceWriter::choose_primitives(const GltfDocument& input, const Character& ch) {
  for (size_t r = 0; r < ch.primitives.size(); ++r) {
    const PrimitiveRange& p = ch.primitives[r];
    if (p.vertex_count == 0 || p.triangle_count == 0) continue;
    written_.push_back(r);
    const int m = input.primitive_material(p.mesh, p.primitive);
    if (m >= 0) used_materials_.insert(m);
  }
}

void GlbSequenceWriter::lay_out_primitives(const GltfDocument& input, const Character& ch,
                                           const std::vector<float>* texcoord1, GlbBuilder& b, Json& out) {
  json& accessors = out.accessors;
  // Frame data first; its offsets in the template are fixed from here on.
  // Vertex views are shared by the primitives' accessors, which the spec
  // allows only with an explicit byteStride.
  const uint32_t n = vertex_count_;
  uint32_t uv_count = 0;
  for (size_t r : written_)
    if (ch.primitives[r].has_uv || texcoord1) uv_count += ch.primitives[r].vertex_count;
  const int position_view = b.add_view(nullptr, size_t(n) * 12, kArrayBuffer, 12);
  positions_in_bin_ = b.views().back().offset;
  const int normal_view = b.add_view(nullptr, size_t(n) * 12, kArrayBuffer, 12);
  normals_in_bin_ = b.views().back().offset;
  const int uv_view = uv_count ? b.add_view(nullptr, size_t(uv_count) * 8, kArrayBuffer, 8) : -1;
  const size_t uv_in_bin = uv_count ? b.views().back().offset : 0;
  const int uv1_view = texcoord1 ? b.add_view(texcoord1->data(), size_t(n) * 8, kArrayBuffer, 8) : -1;

  const json slot3 = json::array({kSlotToken, kSlotToken, kSlotToken});
  json& primitives = out.primitives;
  uint32_t uv_at = 0;
  for (size_t r : written_) {
    const PrimitiveRange& p = ch.primitives[r];
    json attributes;
    attributes["POSITION"] = accessors.size();
    accessors.push_back({{"bufferView", position_view}, {"byteOffset", size_t(p.first_vertex) * 12},
                         {"componentType", kFloat}, {"count", p.vertex_count}, {"type", "VEC3"},
                         {"max", slot3}, {"min", slot3}});
    attributes["NORMAL"] = accessors.size();
    accessors.push_back({{"bufferView", normal_view}, {"byteOffset", size_t(p.first_vertex) * 12},
                         {"componentType", kFloat}, {"count", p.vertex_count}, {"type", "VEC3"}});
    if (p.has_uv || texcoord1) {
      attributes["TEXCOORD_0"] = accessors.size();
      accessors.push_back({{"bufferView", uv_view}, {"byteOffset", size_t(uv_at) * 8},
                           {"componentType", kFloat}, {"count", p.vertex_count}, {"type", "VEC2"}});
      if (p.has_uv)  // else zeros
        std::memcpy(&b.bin()[uv_in_bin + size_t(uv_at) * 8], ch.uvs.data() + size_t(p.first_vertex) * 2,
                    size_t(p.vertex_count) * 8);
      uv_at += p.vertex_count;
    }
    if (texcoord1) {
      attributes["TEXCOORD_1"] = accessors.size();
      accessors.push_back({{"bufferView", uv1_view}, {"byteOffset", size_t(p.first_vertex) * 8},
                           {"componentType", kFloat}, {"count", p.vertex_count}, {"type", "VEC2"}});
    }
    int type;
    const int view = add_indices(ch, p, b, type);
    json prim = {{"attributes", attributes}, {"indices", accessors.size()}};
    accessors.push_back({{"bufferView", view}, {"componentType", type}, {"count", size_t(p.triangle_count) * 3},
                         {"type", "SCALAR"}});
    const int m = input.primitive_material(p.mesh, p.primitive);
    if (used_materials_.count(m)) prim["material"] = m;  // renumbered by the caller
    primitives.push_back(std::move(prim));
    Bounds bounds;
    bounds.first_vertex = p.first_vertex;
    bounds.vertex_count = p.vertex_count;
    bounds_.push_back(bounds);
  }
}

std::string GlbSequenceWriter::document(const GltfDocument& input, const Character& ch, Json& laid_out, Appearance look,
                                        const GlbBuilder& b) const {
  json accessors = std::move(laid_out.accessors), primitives = std::move(laid_out.primitives);
  for (auto& prim : primitives)
    if (prim.contains("material")) prim["material"] = look.material_index.at(prim["material"].get<int>());
  json doc;
  // "accessors" sorts first among the members (nlohmann keeps keys sorted) and
  // holds no input text, so the first slot tokens in the dump are the bounds.
  doc["accessors"] = std::move(accessors);
  doc["asset"] = {{"version", "2.0"}, {"generator", "volskin"}};
  if (!input.copyright().empty()) doc["asset"]["copyright"] = input.copyright();
  doc["bufferViews"] = views_json(b);
  doc["buffers"] = json::array({{{"byteLength", b.bin().size()}}});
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
      for (const auto& r : input.extensions_required())
        if (r == e) doc["extensionsRequired"].push_back(e);
    }
  }
  return doc.dump();
}

// Replaces the slot tokens by fixed-width fields, in order: per primitive the
// POSITION accessor's "max" (sorts before "min"), then its "min". Returns the
// JSON text; the slots' offsets in it go into bounds_.
std::string GlbSequenceWriter::place_slots(const std::string& dumped) {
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
  // The JSON text starts after the 12-byte header and the 8-byte chunk header.
  for (size_t b = 0; b < bounds_.size(); ++b)
    for (size_t c = 0; c < 3; ++c) {
      bounds_[b].max_slot[c] = 20 + slots[b * 6 + c];
      bounds_[b].min_slot[c] = 20 + slots[b * 6 + 3 + c];
    }
  return text;
}

GlbSequenceWriter::GlbSequenceWriter(const Character& ch, const std::vector<float>* texcoord1, bool embed_images)
    : vertex_count_(ch.vertex_count()) {
  if (!ch.document) throw InternalError("GlbSequenceWriter: the character has no input document");
  if (texcoord1 && texcoord1->size() != size_t(vertex_count_) * 2)
    throw InternalError("GlbSequenceWriter: texcoord1 needs 2 floats per vertex");
  const GltfDocument& input = *ch.document;
  choose_primitives(input, ch);
  GlbBuilder b;
  Json laid_out;
  lay_out_primitives(input, ch, texcoord1, b, laid_out);
  Appearance look = carry_appearance(input, used_materials_, b, warnings_, embed_images ? nullptr : &image_files_);
  b.pad();
  const std::string text = place_slots(document(input, ch, laid_out, std::move(look), b));
  template_ = GlbBuilder::container(text, b.bin());
  const size_t bin_at = 28 + text.size();
  positions_at_ = bin_at + positions_in_bin_;
  normals_at_ = bin_at + normals_in_bin_;
  // Until format() fills them: zero positions with matching (zero) bounds.
  for (size_t k = 0; k < bounds_.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      write_slot(&template_[bounds_[k].max_slot[c]], 0.0f);
      write_slot(&template_[bounds_[k].min_slot[c]], 0.0f);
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
