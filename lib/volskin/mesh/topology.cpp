#include "volskin/topology.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "mesh/components.h"
#include "mesh/hole_filling.h"
#include "mesh/volume.h"
#include "mesh/weld.h"
#include "volskin/math.h"

namespace volskin {
namespace {

void classify(Component& c, const uint32_t* tris) {
  const EdgeCounts e = count_edges(tris, c.triangle_count);
  c.boundary_edges = e.boundary;
  c.nonmanifold_edges = e.nonmanifold;
  c.misoriented_edges = e.misoriented;
  c.closed = e.closed();
  c.open_reason = open_reason(e);
}

// Weld, then union-find over welded vertices joined by non-degenerate
// triangles; fills weld, representative, welded_rest, degenerate_triangles and
// returns each triangle's welded triple and component (UINT32_MAX: degenerate).
struct Grouping {
  std::vector<uint32_t> welded_triangles, triangle_component, vertex_component;
};

Grouping find_components(const MeshArrays& mesh, Topology& topo) {
  const uint32_t nv = mesh.vertex_count;
  topo.weld.assign(nv, 0);
  const size_t groups = mesh.group_first.empty() ? 1 : mesh.group_first.size();
  std::vector<int> group_of_welded;
  for (size_t g = 0; g < groups; ++g) {
    const uint32_t first = mesh.group_first.empty() ? 0 : mesh.group_first[g];
    const uint32_t last = g + 1 < groups ? mesh.group_first[g + 1] : nv;
    weld_exact(mesh.positions, first, last, topo.weld, topo.representative);
    group_of_welded.resize(topo.representative.size(), int(g));
  }
  const uint32_t nw = topo.welded_count();
  topo.welded_rest.resize(size_t(nw) * 3);
  gather_welded(topo, mesh.positions, topo.welded_rest.data());

  const uint32_t nt = mesh.triangle_count;
  Grouping out;
  out.welded_triangles.resize(size_t(nt) * 3);
  out.triangle_component.assign(nt, UINT32_MAX);
  std::vector<char> degenerate(nt, 0);
  UnionFind uf(nw);
  for (uint32_t t = 0; t < nt; ++t) {
    uint32_t w[3];
    for (int k = 0; k < 3; ++k) w[k] = out.welded_triangles[t * 3 + uint32_t(k)] = topo.weld[mesh.triangles[t * 3 + uint32_t(k)]];
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) {
      degenerate[t] = 1;
      ++topo.degenerate_triangles;
      continue;
    }
    uf.unite(w[0], w[1]);
    uf.unite(w[0], w[2]);
  }
  std::vector<uint32_t> root_component(nw, UINT32_MAX);
  for (uint32_t t = 0; t < nt; ++t) {
    if (degenerate[t]) continue;
    const uint32_t r = uf.find(out.welded_triangles[t * 3]);
    if (root_component[r] == UINT32_MAX) {
      root_component[r] = uint32_t(topo.components.size());
      Component c;
      c.instance = group_of_welded[out.welded_triangles[t * 3]];
      c.first_input_triangle = t;
      topo.components.push_back(c);
    }
    out.triangle_component[t] = root_component[r];
  }
  out.vertex_component.assign(nw, UINT32_MAX);
  for (uint32_t w = 0; w < nw; ++w) out.vertex_component[w] = root_component[uf.find(w)];
  return out;
}

// Triangles and vertices grouped by component (a counting sort keeps input order).
void group_by_component(const Grouping& g, Topology& topo) {
  const size_t nc = topo.components.size();
  const size_t nt = g.triangle_component.size(), nw = g.vertex_component.size();
  std::vector<uint32_t> tcount(nc, 0), vcount(nc, 0);
  for (size_t t = 0; t < nt; ++t)
    if (g.triangle_component[t] != UINT32_MAX) ++tcount[g.triangle_component[t]];
  for (size_t w = 0; w < nw; ++w)
    if (g.vertex_component[w] != UINT32_MAX) ++vcount[g.vertex_component[w]];
  topo.welded_component = g.vertex_component;
  uint32_t toff = 0, voff = 0;
  for (size_t c = 0; c < nc; ++c) {
    topo.components[c].first_triangle = toff, topo.components[c].triangle_count = tcount[c];
    topo.components[c].first_vertex = voff, topo.components[c].vertex_count = vcount[c];
    toff += tcount[c], voff += vcount[c];
  }
  topo.component_triangles.resize(size_t(toff) * 3);
  topo.component_vertices.resize(voff);
  std::vector<uint32_t> tfill(nc, 0), vfill(nc, 0);
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t c = g.triangle_component[t];
    if (c == UINT32_MAX) continue;
    const size_t at = (size_t(topo.components[c].first_triangle) + tfill[c]++) * 3;
    std::copy_n(g.welded_triangles.begin() + long(t) * 3, 3, topo.component_triangles.begin() + long(at));
  }
  for (size_t w = 0; w < nw; ++w) {
    const uint32_t c = g.vertex_component[w];
    if (c != UINT32_MAX) topo.component_vertices[topo.components[c].first_vertex + vfill[c]++] = uint32_t(w);
  }
}

// An open part's triangles with caps appended (in `capped`), when capping its
// boundary loops closes it: not so for a non-manifold or misoriented part, nor
// a flat strip (capped on both sides it becomes non-manifold instead).
bool caps_close(const Topology& topo, const Component& c, std::vector<uint32_t>& capped) {
  if (c.closed || c.nonmanifold_edges || c.misoriented_edges) return false;
  const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
  capped.assign(tris, tris + size_t(c.triangle_count) * 3);
  return cap_boundary_loops(tris, c.triangle_count, topo.welded_rest.data(), capped) &&
         count_edges(capped.data(), uint32_t(capped.size() / 3)).closed();
}

// Caps go at the end of each component's range, so its real triangles stay first.
void close_holes(Topology& topo) {
  std::vector<uint32_t> grouped, capped;
  grouped.reserve(topo.component_triangles.size());
  uint32_t offset = 0;
  for (Component& c : topo.components) {
    const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
    grouped.insert(grouped.end(), tris, tris + size_t(c.triangle_count) * 3);
    if (caps_close(topo, c, capped)) {
      grouped.insert(grouped.end(), capped.begin() + long(c.triangle_count) * 3, capped.end());
      c.cap_triangles = uint32_t(capped.size() / 3) - c.triangle_count;
      c.closed = true;
      c.boundary_edges = 0;
      c.open_reason.clear();
    }
    c.first_triangle = offset;
    c.triangle_count += c.cap_triangles;
    offset += c.triangle_count;
  }
  topo.component_triangles.swap(grouped);
}

// Rest areas (for area-weighted means; real triangles only) and volumes.
void measure(Topology& topo) {
  topo.vertex_area.assign(topo.welded_count(), 0.0);
  for (size_t ci = 0; ci < topo.components.size(); ++ci) {
    Component& c = topo.components[ci];
    const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
    for (uint32_t t = 0; t + c.cap_triangles < c.triangle_count; ++t) {
      const double* p0 = &topo.welded_rest[size_t(tris[t * 3]) * 3];
      const double* p1 = &topo.welded_rest[size_t(tris[t * 3 + 1]) * 3];
      const double* p2 = &topo.welded_rest[size_t(tris[t * 3 + 2]) * 3];
      const Vec3 e1{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
      const Vec3 e2{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
      const Vec3 n = cross(e1, e2);
      const double area = 0.5 * std::sqrt(dot(n, n));
      c.rest_area += area;
      for (int k = 0; k < 3; ++k) topo.vertex_area[tris[t * 3 + uint32_t(k)]] += area / 3;
    }
    c.rest_volume = signed_volume(tris, c.triangle_count, topo.welded_rest.data());
    if (c.closed) topo.closed_components.push_back(uint32_t(ci));
  }
}

// Copies of a welded vertex share a recomputed normal unless the input gave
// them different normals (a hard edge), which is kept.
void find_normal_groups(const MeshArrays& mesh, Topology& topo) {
  const uint32_t nv = mesh.vertex_count;
  topo.normal_group.assign(nv, 0);
  std::unordered_map<ExactKey, uint32_t, ExactKeyHash> groups;
  std::unordered_map<uint32_t, uint32_t> smooth;  // welded id -> group, for vertices without a normal
  for (uint32_t v = 0; v < nv; ++v) {
    uint32_t g;
    if (mesh.normals && mesh.has_normal && mesh.has_normal[v]) {
      const double* n = mesh.normals + size_t(v) * 3;
      const ExactKey key{{uint64_t(topo.weld[v]), exact_bits(n[0]), exact_bits(n[1]), exact_bits(n[2])}};
      g = groups.emplace(key, topo.normal_group_count).first->second;
    } else {
      g = smooth.emplace(topo.weld[v], topo.normal_group_count).first->second;
    }
    if (g == topo.normal_group_count) ++topo.normal_group_count;
    topo.normal_group[v] = g;
  }
}

}  // namespace

void gather_welded(const Topology& topo, const double* positions, double* welded) {
  const size_t n = topo.representative.size();
  for (size_t w = 0; w < n; ++w) {
    const double* p = positions + size_t(topo.representative[w]) * 3;
    welded[w * 3] = p[0];
    welded[w * 3 + 1] = p[1];
    welded[w * 3 + 2] = p[2];
  }
}

double component_volume(const Topology& topo, const Component& c, const double* welded) {
  return signed_volume(topo.component_triangles.data() + size_t(c.first_triangle) * 3, c.triangle_count, welded);
}

size_t closable_parts(const Topology& topo) {
  std::vector<uint32_t> capped;
  return size_t(std::count_if(topo.components.begin(), topo.components.end(),
                              [&](const Component& c) { return caps_close(topo, c, capped); }));
}

Topology build_topology(const MeshArrays& mesh, const TopologyOptions& options) {
  Topology topo;
  group_by_component(find_components(mesh, topo), topo);
  for (Component& c : topo.components) classify(c, topo.component_triangles.data() + size_t(c.first_triangle) * 3);
  if (options.close_holes) close_holes(topo);
  measure(topo);
  find_normal_groups(mesh, topo);
  return topo;
}

}  // namespace volskin
