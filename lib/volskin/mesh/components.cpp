#include "mesh/components.h"

#include <algorithm>

namespace volskin {

EdgeCounts count_edges(const uint32_t* tris, uint32_t count) {
  // One entry per directed edge, keyed by its undirected edge; the low bit says
  // which way it runs.
  std::vector<uint64_t> edges;
  edges.reserve(size_t(count) * 3);
  for (uint32_t t = 0; t < count; ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = tris[t * 3 + uint32_t(e)], b = tris[t * 3 + uint32_t((e + 1) % 3)];
      const uint64_t lo = std::min(a, b), hi = std::max(a, b);
      edges.push_back(((lo << 32 | hi) << 1) | (a < b ? 0u : 1u));
    }
  std::sort(edges.begin(), edges.end());
  EdgeCounts c;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && (edges[j] >> 1) == (edges[i] >> 1)) ++j;
    const size_t uses = j - i;
    if (uses == 1) ++c.boundary;
    else if (uses > 2) ++c.nonmanifold;
    else if ((edges[i] & 1) == (edges[i + 1] & 1)) ++c.misoriented;
    i = j;
  }
  return c;
}

std::string open_reason(const EdgeCounts& c) {
  std::string r;
  auto add = [&](uint32_t n, const char* what) {
    if (n) r += (r.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(c.boundary, "boundary edges (used by one triangle)");
  add(c.nonmanifold, "non-manifold edges (used by three or more triangles)");
  add(c.misoriented, "edges whose triangles disagree on orientation");
  return r;
}

}  // namespace volskin
