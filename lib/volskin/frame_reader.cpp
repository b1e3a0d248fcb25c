#include "volskin/frame_reader.h"

#include <tiny_gltf.h>

#include <cmath>

#include "volskin/accessor.h"
#include "volskin/errors.h"
#include "volskin/gltf_reader.h"
#include "volskin/topology.h"

namespace volskin {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

ObjMesh read_gltf_frame(const std::string& path) {
  tinygltf::Model model;
  read_gltf_model(path, model);
  ObjMesh out;
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    const int mesh = model.nodes[n].mesh;
    if (mesh < 0 || size_t(mesh) >= model.meshes.size()) continue;
    for (size_t p = 0; p < model.meshes[size_t(mesh)].primitives.size(); ++p) {
      const auto& prim = model.meshes[size_t(mesh)].primitives[p];
      const std::string field = "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
      const auto it = prim.attributes.find("POSITION");
      if (it == prim.attributes.end()) throw InputError(path, field + ".attributes", "has no POSITION");
      const AccessorData pos = read_accessor(model, it->second, path, field + ".attributes.POSITION");
      const uint32_t base = uint32_t(out.positions.size() / 3);
      out.positions.insert(out.positions.end(), pos.values.begin(), pos.values.end());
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

}  // namespace

ObjMesh read_frame(const std::string& path) {
  if (ends_with(path, ".obj")) return read_obj(path);
  if (ends_with(path, ".glb") || ends_with(path, ".gltf")) return read_gltf_frame(path);
  throw InputError(path, "", "not a frame file (.obj, .glb or .gltf)");
}

double frame_volume(const ObjMesh& mesh) {
  // A one-joint character over the frame, so the topology code does the welding.
  Character ch;
  ch.nodes.resize(1);
  ch.nodes[0].mesh = 0;
  ch.mesh_names = {""};
  Instance inst;
  inst.node = 0, inst.mesh = 0;
  inst.vertex_count = uint32_t(mesh.positions.size() / 3);
  inst.triangle_count = uint32_t(mesh.triangles.size() / 3);
  ch.instances.push_back(inst);
  PrimitiveRange prim;
  prim.instance = 0, prim.mesh = 0, prim.primitive = 0;
  prim.vertex_count = inst.vertex_count, prim.triangle_count = inst.triangle_count;
  ch.primitives.push_back(prim);
  ch.rest_positions = mesh.positions;
  ch.rest_normals.assign(mesh.positions.size(), 0.0);
  ch.has_normal.assign(inst.vertex_count, 0);
  ch.triangles = mesh.triangles;
  const Topology topo = build_topology(ch);
  if (topo.closed_components.empty()) return NAN;
  double v = 0;
  for (uint32_t c : topo.closed_components) v += topo.components[c].rest_volume;
  return v;
}

}  // namespace volskin
