// build_topology for a character: the plain-array topology with one weld group
// per skinned mesh node, and parts named after the glTF objects they come from.
#include "volskin/character.h"
#include "volskin/topology.h"

namespace volskin {

Topology build_topology(const Character& ch, const TopologyOptions& options) {
  MeshArrays mesh;
  mesh.positions = ch.rest_positions.data();
  mesh.vertex_count = ch.vertex_count();
  mesh.triangles = ch.triangles.data();
  mesh.triangle_count = ch.triangle_count();
  mesh.normals = ch.rest_normals.data();
  mesh.has_normal = ch.has_normal.data();
  for (const Instance& inst : ch.instances) mesh.group_first.push_back(inst.first_vertex);
  Topology topo = build_topology(mesh, options);

  std::vector<uint32_t> part_of_instance(ch.instances.size(), 0);
  for (Component& c : topo.components) {
    const uint32_t t = c.first_input_triangle;
    for (size_t p = 0; p < ch.primitives.size(); ++p)
      if (t >= ch.primitives[p].first_triangle && t < ch.primitives[p].first_triangle + ch.primitives[p].triangle_count)
        c.primitive = int(p);
    const Instance& inst = ch.instances[size_t(c.instance)];
    const Node& node = ch.nodes[size_t(inst.node)];
    const std::string& mesh_name = ch.mesh_names[size_t(inst.mesh)];
    c.label = "node " + std::to_string(inst.node) + (node.name.empty() ? "" : " '" + node.name + "'") + " mesh " +
              std::to_string(inst.mesh) + (mesh_name.empty() ? "" : " '" + mesh_name + "'") + " primitive " +
              std::to_string(ch.primitives[size_t(c.primitive)].primitive) + " part " +
              std::to_string(part_of_instance[size_t(c.instance)]++);
  }
  return topo;
}

}  // namespace volskin
