#include "gltf/vertex_scalar.h"

#include <tiny_gltf.h>

#include "gltf/accessor.h"
#include "gltf/model.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

// "COLOR_0.r" -> ("COLOR_0", 0); "_VOLSKIN_GAMMA" -> (same, -1).
std::pair<std::string, int> split_channel(const std::string& spec) {
  const size_t dot = spec.rfind('.');
  if (dot == std::string::npos || dot + 2 != spec.size()) return {spec, -1};
  static const std::string names = "rgbaxyzw";
  const size_t at = names.find(spec[dot + 1]);
  if (at == std::string::npos) return {spec, -1};
  return {spec.substr(0, dot), int(at % 4)};
}

}  // namespace

std::vector<double> read_vertex_scalar(const Character& ch, const std::string& spec, double missing,
                                       std::vector<std::string>& warnings) {
  if (!ch.document) throw InputError(ch.source, "", "painted weights need the input file (load_character)");
  const tinygltf::Model& model = model_of(*ch.document);
  const auto [name, channel] = split_channel(spec);
  std::vector<double> out(ch.vertex_count(), missing);
  size_t found = 0;
  std::string without;
  for (const PrimitiveRange& r : ch.primitives) {
    const tinygltf::Primitive& prim = model.meshes[size_t(r.mesh)].primitives[size_t(r.primitive)];
    const std::string field = "meshes[" + std::to_string(r.mesh) + "].primitives[" + std::to_string(r.primitive) +
                              "].attributes." + name;
    const auto it = prim.attributes.find(name);
    if (it == prim.attributes.end()) {
      without += (without.empty() ? "" : ", ") + field.substr(0, field.find(".attributes"));
      continue;
    }
    const AccessorData a = read_accessor(model, it->second, ch.source, field);
    if (a.count != r.vertex_count)
      throw InputError(ch.source, field, "has " + std::to_string(a.count) + " elements for " +
                                             std::to_string(r.vertex_count) + " vertices");
    const int c = channel < 0 ? 0 : channel;
    if (c >= a.components || (channel < 0 && a.components != 1))
      throw InputError(ch.source, field, channel < 0 ? "is not SCALAR: name a channel, e.g. " + name + ".r"
                                                     : "has no channel '" + spec.substr(spec.size() - 1) + "'");
    for (uint32_t v = 0; v < r.vertex_count; ++v) out[r.first_vertex + v] = a.values[size_t(v) * size_t(a.components) + size_t(c)];
    ++found;
  }
  if (!found) throw InputError(ch.source, "meshes", "no skinned primitive has the attribute '" + name + "'");
  if (!without.empty())
    warnings.push_back("painted weights '" + spec + "': " + without + " have none; their vertices use " +
                       std::to_string(missing));
  return out;
}

}  // namespace volskin
