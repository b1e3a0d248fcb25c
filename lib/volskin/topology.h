// The real topology behind a glTF mesh: glTF splits vertices at UV and normal
// seams, so coincident vertices are welded (per skinned mesh node) before
// components are found and classified closed or open.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "volskin/character.h"

namespace volskin {

struct Component {
  int instance = -1;                 // index into Character::instances
  int primitive = -1;                // index into Character::primitives of its first triangle
  uint32_t first_triangle = 0, triangle_count = 0;  // into Topology::component_triangles (triples)
  uint32_t first_vertex = 0, vertex_count = 0;      // into Topology::component_vertices
  bool closed = false;
  uint32_t boundary_edges = 0;       // edges used by one triangle
  uint32_t nonmanifold_edges = 0;    // edges used by three or more
  uint32_t misoriented_edges = 0;    // edges whose two triangles traverse it the same way
  uint32_t cap_triangles = 0;        // virtual triangles closing boundary loops (--close-holes),
                                     // the last ones of the component's range; never written out
  double rest_volume = 0;            // signed, bind pose (mesh as stored)
  double rest_area = 0;
  std::string label;                 // human-readable name for messages
  std::string open_reason;           // empty when closed
};

struct Topology {
  std::vector<uint32_t> weld;            // per vertex: welded vertex id
  std::vector<uint32_t> representative;  // per welded vertex: its first glTF vertex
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

/// Welds, finds components, classifies them and measures their rest volumes.
/// With `close_holes`, an open component whose boundary is a set of simple
/// loops is capped (hole_filling.h) and counts as closed.
Topology build_topology(const Character& ch, bool close_holes = false);

/// Copies each welded vertex's position (from its representative) into `welded`.
void gather_welded(const Topology& topo, const double* positions, double* welded);

}  // namespace volskin
