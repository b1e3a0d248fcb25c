#include "mesh/hole_filling.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <unordered_map>

namespace volskin {

bool cap_boundary_loops(const uint32_t* tris, size_t count, const double* pos, std::vector<uint32_t>& caps) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  auto key = [](uint32_t a, uint32_t b) { return uint64_t(a) << 32 | b; };
  std::unordered_map<uint64_t, int> directed;
  for (size_t t = 0; t < count; ++t)
    for (int e = 0; e < 3; ++e) ++directed[key(tris[t * 3 + size_t(e)], tris[t * 3 + size_t((e + 1) % 3)])];
  // Boundary edges run a -> b inside the mesh with no b -> a; the cap must run b -> a.
  std::unordered_map<uint32_t, uint32_t> next;  // a -> b along the boundary
  for (const auto& [k, n] : directed) {
    const uint32_t a = uint32_t(k >> 32), b = uint32_t(k);
    if (directed.count(key(b, a))) continue;
    if (n != 1 || next.count(a)) return false;  // pinched or non-manifold boundary
    next[a] = b;
  }
  std::vector<uint32_t> out;
  std::vector<uint32_t> starts;
  for (const auto& [a, b] : next) starts.push_back(a);
  std::sort(starts.begin(), starts.end());  // deterministic loop order
  std::unordered_map<uint32_t, char> used;
  for (uint32_t start : starts) {
    if (used[start]) continue;
    std::vector<uint32_t> loop;
    for (uint32_t v = start;;) {
      if (used[v]) return false;
      used[v] = 1;
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end()) return false;
      v = it->second;
      if (v == start) break;
    }
    if (loop.size() < 3) return false;
    std::vector<Kernel::Point_3> polyline;
    for (uint32_t v : loop) polyline.emplace_back(pos[v * 3], pos[v * 3 + 1], pos[v * 3 + 2]);
    std::vector<CGAL::Triple<int, int, int>> patch;
    CGAL::Polygon_mesh_processing::triangulate_hole_polyline(polyline, std::back_inserter(patch));
    if (patch.size() != loop.size() - 2) return false;
    // The loop runs the mesh's way (v0 -> v1); the cap must run v1 -> v0.
    bool flip = false;
    for (const auto& t : patch) {
      const int c[3] = {t.first, t.second, t.third};
      for (int e = 0; e < 3; ++e)
        if (c[e] == 0 && c[(e + 1) % 3] == 1) flip = true;
    }
    for (const auto& t : patch) {
      const uint32_t a = loop[size_t(t.first)], b = loop[size_t(t.second)], c = loop[size_t(t.third)];
      if (flip) out.insert(out.end(), {a, c, b});
      else out.insert(out.end(), {a, b, c});
    }
  }
  caps.insert(caps.end(), out.begin(), out.end());
  return true;
}

}  // namespace volskin
