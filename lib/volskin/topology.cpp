#include "volskin/topology.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <unordered_map>

#include "volskin/hole_filling.h"
#include "volskin/volume.h"

namespace volskin {
namespace {

// Exact bit patterns of up to four numbers: welding wants equality, not nearness.
struct Key {
  uint64_t v[4];
  bool operator==(const Key& o) const {
    return v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2] && v[3] == o.v[3];
  }
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = 0x243F6A8885A308D3ull;
    for (uint64_t x : k.v) h = (h ^ x) * 0x9E3779B97F4A7C15ull + (h >> 29);
    return size_t(h);
  }
};

uint64_t bits(double x) {
  if (x == 0) x = 0;  // -0 and +0 are the same position
  uint64_t u;
  std::memcpy(&u, &x, 8);
  return u;
}

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

void classify(Component& c, const uint32_t* tris) {
  // One entry per directed edge, keyed by its undirected edge; the low bit says
  // which way it runs.
  std::vector<uint64_t> edges;
  edges.reserve(size_t(c.triangle_count) * 3);
  for (uint32_t t = 0; t < c.triangle_count; ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = tris[t * 3 + uint32_t(e)], b = tris[t * 3 + uint32_t((e + 1) % 3)];
      const uint64_t lo = std::min(a, b), hi = std::max(a, b);
      edges.push_back(((lo << 32 | hi) << 1) | (a < b ? 0u : 1u));
    }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && (edges[j] >> 1) == (edges[i] >> 1)) ++j;
    const size_t uses = j - i;
    if (uses == 1) ++c.boundary_edges;
    else if (uses > 2) ++c.nonmanifold_edges;
    else if ((edges[i] & 1) == (edges[i + 1] & 1)) ++c.misoriented_edges;
    i = j;
  }
  c.closed = c.boundary_edges == 0 && c.nonmanifold_edges == 0 && c.misoriented_edges == 0;
  if (!c.closed) {
    std::string r;
    auto add = [&](uint32_t n, const char* what) {
      if (n) r += (r.empty() ? "" : ", ") + std::to_string(n) + " " + what;
    };
    add(c.boundary_edges, "boundary edges (used by one triangle)");
    add(c.nonmanifold_edges, "non-manifold edges (used by three or more triangles)");
    add(c.misoriented_edges, "edges whose triangles disagree on orientation");
    c.open_reason = r;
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

Topology build_topology(const Character& ch, bool close_holes) {
  Topology topo;
  const uint32_t nv = ch.vertex_count();
  topo.weld.assign(nv, 0);

  // Weld exact-equal rest positions within each instance.
  for (const Instance& inst : ch.instances) {
    std::unordered_map<Key, uint32_t, KeyHash> seen;
    seen.reserve(inst.vertex_count);
    for (uint32_t v = inst.first_vertex; v < inst.first_vertex + inst.vertex_count; ++v) {
      const double* p = ch.rest_positions.data() + size_t(v) * 3;
      const auto ins = seen.emplace(Key{{bits(p[0]), bits(p[1]), bits(p[2]), 0}}, topo.welded_count());
      if (ins.second) topo.representative.push_back(v);
      topo.weld[v] = ins.first->second;
    }
  }
  const uint32_t nw = topo.welded_count();
  topo.welded_rest.resize(size_t(nw) * 3);
  gather_welded(topo, ch.rest_positions.data(), topo.welded_rest.data());

  // Components: union-find over welded vertices joined by non-degenerate triangles.
  const uint32_t nt = ch.triangle_count();
  std::vector<uint32_t> wt(size_t(nt) * 3);
  std::vector<char> degenerate(nt, 0);
  UnionFind uf(nw);
  for (uint32_t t = 0; t < nt; ++t) {
    const uint32_t a = topo.weld[ch.triangles[t * 3]], b = topo.weld[ch.triangles[t * 3 + 1]],
                   c = topo.weld[ch.triangles[t * 3 + 2]];
    wt[t * 3] = a, wt[t * 3 + 1] = b, wt[t * 3 + 2] = c;
    if (a == b || b == c || a == c) {
      degenerate[t] = 1;
      ++topo.degenerate_triangles;
      continue;
    }
    uf.unite(a, b);
    uf.unite(a, c);
  }
  std::vector<uint32_t> root_component(nw, UINT32_MAX);
  std::vector<uint32_t> tri_component(nt, UINT32_MAX);
  for (uint32_t t = 0; t < nt; ++t) {
    if (degenerate[t]) continue;
    const uint32_t r = uf.find(wt[t * 3]);
    if (root_component[r] == UINT32_MAX) {
      root_component[r] = uint32_t(topo.components.size());
      Component c;
      // Triangles are in instance order, so the first triangle names the instance.
      for (size_t i = 0; i < ch.instances.size(); ++i)
        if (t >= ch.instances[i].first_triangle &&
            t < ch.instances[i].first_triangle + ch.instances[i].triangle_count)
          c.instance = int(i);
      for (size_t p = 0; p < ch.primitives.size(); ++p)
        if (t >= ch.primitives[p].first_triangle &&
            t < ch.primitives[p].first_triangle + ch.primitives[p].triangle_count)
          c.primitive = int(p);
      topo.components.push_back(c);
    }
    tri_component[t] = root_component[r];
  }

  // Group triangles and vertices by component (counting sort keeps input order).
  const size_t nc = topo.components.size();
  std::vector<uint32_t> tcount(nc, 0), vcount(nc, 0);
  for (uint32_t t = 0; t < nt; ++t)
    if (tri_component[t] != UINT32_MAX) ++tcount[tri_component[t]];
  std::vector<uint32_t> vert_component(nw, UINT32_MAX);
  for (uint32_t w = 0; w < nw; ++w) {
    const uint32_t r = uf.find(w);
    if (root_component[r] != UINT32_MAX) {
      vert_component[w] = root_component[r];
      ++vcount[vert_component[w]];
    }
  }
  topo.welded_component = vert_component;
  uint32_t toff = 0, voff = 0;
  for (size_t c = 0; c < nc; ++c) {
    topo.components[c].first_triangle = toff, topo.components[c].triangle_count = tcount[c];
    topo.components[c].first_vertex = voff, topo.components[c].vertex_count = vcount[c];
    toff += tcount[c], voff += vcount[c];
  }
  topo.component_triangles.resize(size_t(toff) * 3);
  topo.component_vertices.resize(voff);
  std::vector<uint32_t> tfill(nc, 0), vfill(nc, 0);
  for (uint32_t t = 0; t < nt; ++t) {
    const uint32_t c = tri_component[t];
    if (c == UINT32_MAX) continue;
    const size_t at = (size_t(topo.components[c].first_triangle) + tfill[c]++) * 3;
    std::copy(wt.begin() + long(t) * 3, wt.begin() + long(t) * 3 + 3, topo.component_triangles.begin() + long(at));
  }
  for (uint32_t w = 0; w < nw; ++w) {
    const uint32_t c = vert_component[w];
    if (c != UINT32_MAX) topo.component_vertices[topo.components[c].first_vertex + vfill[c]++] = w;
  }

  for (Component& c : topo.components) classify(c, topo.component_triangles.data() + size_t(c.first_triangle) * 3);
  if (close_holes) {
    // Caps go at the end of each component's range, so its real triangles stay first.
    std::vector<uint32_t> grouped;
    grouped.reserve(topo.component_triangles.size());
    uint32_t offset = 0;
    for (Component& c : topo.components) {
      const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
      grouped.insert(grouped.end(), tris, tris + size_t(c.triangle_count) * 3);
      if (!c.closed && c.nonmanifold_edges == 0 && c.misoriented_edges == 0) {
        std::vector<uint32_t> capped(tris, tris + size_t(c.triangle_count) * 3);
        // Keep the caps only if they really close the part (a flat strip capped
        // on both sides, say, becomes non-manifold instead).
        Component trial;
        if (cap_boundary_loops(tris, c.triangle_count, topo.welded_rest.data(), capped)) {
          trial.triangle_count = uint32_t(capped.size() / 3);
          classify(trial, capped.data());
        }
        if (trial.closed) {
          grouped.insert(grouped.end(), capped.begin() + long(c.triangle_count) * 3, capped.end());
          c.cap_triangles = trial.triangle_count - c.triangle_count;
          c.closed = true;
          c.boundary_edges = 0;
          c.open_reason.clear();
        }
      }
      c.first_triangle = offset;
      c.triangle_count += c.cap_triangles;
      offset += c.triangle_count;
    }
    topo.component_triangles.swap(grouped);
  }

  // Rest areas (for area-weighted means; real triangles only) and volumes.
  topo.vertex_area.assign(nw, 0.0);
  std::vector<uint32_t> per_instance(ch.instances.size(), 0);
  for (size_t ci = 0; ci < nc; ++ci) {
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
    const Instance& inst = ch.instances[size_t(c.instance)];
    const Node& node = ch.nodes[size_t(inst.node)];
    const std::string& mesh = ch.mesh_names[size_t(inst.mesh)];
    c.label = "node " + std::to_string(inst.node) + (node.name.empty() ? "" : " '" + node.name + "'") +
              " mesh " + std::to_string(inst.mesh) + (mesh.empty() ? "" : " '" + mesh + "'") +
              " primitive " + std::to_string(ch.primitives[size_t(c.primitive)].primitive) + " part " +
              std::to_string(per_instance[size_t(c.instance)]++);
  }

  // Normal groups: copies of a welded vertex share a recomputed normal unless the
  // input gave them different normals (a hard edge), which is kept.
  topo.normal_group.assign(nv, 0);
  std::unordered_map<Key, uint32_t, KeyHash> groups;
  std::unordered_map<uint32_t, uint32_t> smooth;  // welded id -> group, for vertices without NORMAL
  for (uint32_t v = 0; v < nv; ++v) {
    uint32_t g;
    if (ch.has_normal[v]) {
      const double* n = ch.rest_normals.data() + size_t(v) * 3;
      const Key key{{uint64_t(topo.weld[v]), bits(n[0]), bits(n[1]), bits(n[2])}};
      g = groups.emplace(key, topo.normal_group_count).first->second;
    } else {
      g = smooth.emplace(topo.weld[v], topo.normal_group_count).first->second;
    }
    if (g == topo.normal_group_count) ++topo.normal_group_count;
    topo.normal_group[v] = g;
  }
  return topo;
}

}  // namespace volskin
