#include "gltf/static_mesh.h"

#include <string>

#include "gltf/accessor.h"
#include "gltf/model.h"
#include "volskin/errors.h"

namespace volskin {

StaticMesh read_static_mesh(const GltfDocument& doc, bool with_texcoord1) {
  const tinygltf::Model& model = model_of(doc);
  const std::string& path = doc.path;
  StaticMesh out;
  std::vector<double>* texcoord1 = with_texcoord1 ? &out.texcoord1 : nullptr;
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    const int mesh = model.nodes[n].mesh;
    if (mesh < 0 || size_t(mesh) >= model.meshes.size()) continue;
    for (size_t p = 0; p < model.meshes[size_t(mesh)].primitives.size(); ++p) {
      const auto& prim = model.meshes[size_t(mesh)].primitives[p];
      const std::string field = "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
      const auto it = prim.attributes.find("POSITION");
      if (it == prim.attributes.end()) throw InputError(path, field + ".attributes", "has no POSITION");
      const AccessorData pos = read_accessor(model, it->second, path, field + ".attributes.POSITION");
      if (pos.components != 3) throw InputError(path, field + ".attributes.POSITION", "is not VEC3");
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
        throw InputError(path, field + ".mode", "not triangles (volskin writes TRIANGLES)");
      const uint32_t base = uint32_t(out.positions.size() / 3);
      out.positions.insert(out.positions.end(), pos.values.begin(), pos.values.end());
      if (texcoord1) {
        const auto uv = prim.attributes.find("TEXCOORD_1");
        if (uv == prim.attributes.end()) throw InputError(path, field + ".attributes", "has no TEXCOORD_1");
        const AccessorData t = read_accessor(model, uv->second, path, field + ".attributes.TEXCOORD_1");
        if (t.components != 2 || t.count != pos.count)
          throw InputError(path, field + ".attributes.TEXCOORD_1", "is not one VEC2 per vertex");
        texcoord1->insert(texcoord1->end(), t.values.begin(), t.values.end());
      }
      if (prim.indices >= 0) {
        const AccessorData ind = read_accessor(model, prim.indices, path, field + ".indices");
        for (double i : ind.values) {
          if (i >= double(pos.count)) throw InputError(path, field + ".indices", "index out of range");
          out.triangles.push_back(base + uint32_t(i));
        }
      } else {
        for (uint32_t i = 0; i < pos.count; ++i) out.triangles.push_back(base + i);
      }
      if (out.triangles.size() % 3) throw InputError(path, field, "not a triangle list");
    }
  }
  return out;
}

}  // namespace volskin
