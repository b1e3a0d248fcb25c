// The real topology behind a glTF mesh: glTF splits vertices at UV and normal
// seams, so coincident vertices are welded (per skinned mesh node) before
// components are found and classified closed or open.
//
// Two entry points: build_topology(MeshArrays) on plain arrays (any triangle
// mesh, e.g. a frame read back from a file), and build_topology(Character),
// which welds each skinned mesh node on its own and names the parts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace volskin {

struct Character;

struct Component {
  int instance = -1;                 // weld group (Character::instances index for a character)
  int primitive = -1;                // Character::primitives index of its first triangle (-1 on plain arrays)
  uint32_t first_input_triangle = 0; // index of its first triangle in the input's triangle list
  uint32_t first_triangle = 0, triangle_count = 0;  // into Topology::component_triangles (triples)
  uint32_t first_vertex = 0, vertex_count = 0;      // into Topology::component_vertices
  bool closed = false;
  uint32_t boundary_edges = 0;       // edges used by one triangle
  uint32_t nonmanifold_edges = 0;    // edges used by three or more
  uint32_t misoriented_edges = 0;    // edges whose two triangles traverse it the same way
  uint32_t cap_triangles = 0;        // virtual triangles closing boundary loops (close_holes),
                                     // the last ones of the component's range; never written out
  double rest_volume = 0;            // signed, of the positions the topology was built from
  double rest_area = 0;
  std::string label;                 // human-readable name for messages
  std::string open_reason;           // empty when closed
};

struct Topology {
  std::vector<uint32_t> weld;            // per vertex: welded vertex id
  std::vector<uint32_t> representative;  // per welded vertex: its first vertex
  std::vector<double> welded_rest;       // 3 per welded vertex
  std::vector<uint32_t> component_triangles;  // welded triples, grouped by component
  std::vector<uint32_t> component_vertices;   // welded ids, grouped by component
  std::vector<Component> components;
  std::vector<uint32_t> closed_components;    // indices of the closed ones
  std::vector<uint32_t> welded_component;     // per welded vertex: its component, or UINT32_MAX
  std::vector<double> vertex_area;       // per welded vertex: a third of its triangles' rest area
  std::vector<uint32_t> normal_group;    // per vertex: vertices sharing a recomputed normal
  uint32_t normal_group_count = 0;
  uint32_t degenerate_triangles = 0;     // triangles with a repeated welded vertex (kept in output)

  uint32_t welded_count() const { return uint32_t(representative.size()); }
};

/// A triangle mesh on plain arrays, borrowed for the call.
struct MeshArrays {
  const double* positions = nullptr;  // 3 per vertex
  uint32_t vertex_count = 0;
  const uint32_t* triangles = nullptr;  // 3 per triangle, vertex indices
  uint32_t triangle_count = 0;
  // Optional input normals (3 per vertex) and which vertices have one: copies of
  // a welded vertex with different input normals keep apart (a hard edge).
  const double* normals = nullptr;
  const uint8_t* has_normal = nullptr;
  // Vertices are welded only within a group: group g holds vertices
  // [group_first[g], group_first[g + 1]) (vertex_count closes the last). Empty: one group.
  std::vector<uint32_t> group_first;
};

struct TopologyOptions {
  /// Cap an open component whose boundary is a set of simple loops (virtual
  /// triangles, CGAL hole filling) so that it counts as closed.
  bool close_holes = false;
};

/// Welds exactly equal positions, finds components, classifies them and
/// measures their rest volumes and areas.
Topology build_topology(const MeshArrays& mesh, const TopologyOptions& options = {});

/// Open parts of `topo` (built without close_holes) that close_holes would
/// close: what `--close-holes` is worth advising for.
size_t closable_parts(const Topology& topo);

/// The same for a character: each skinned mesh node welded on its own, parts
/// labelled by node, mesh, primitive and part number, input normals kept.
Topology build_topology(const Character& ch, const TopologyOptions& options = {});

/// Copies each welded vertex's position (from its representative) into `welded`.
void gather_welded(const Topology& topo, const double* positions, double* welded);

/// Signed volume of component `c` of `topo` (caps included); `welded`: 3
/// doubles per welded vertex.
double component_volume(const Topology& topo, const Component& c, const double* welded);

}  // namespace volskin
