// Connected components of a triangle mesh and their classification: closed
// (every edge used by exactly two triangles, in opposite directions) or open.
#pragma once

#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

namespace volskin {

struct UnionFind {
  std::vector<uint32_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[a < b ? b : a] = a < b ? a : b;
  }
};

struct EdgeCounts {
  uint32_t boundary = 0;     // used by one triangle
  uint32_t nonmanifold = 0;  // used by three or more
  uint32_t misoriented = 0;  // two triangles traverse it the same way
  bool closed() const { return boundary == 0 && nonmanifold == 0 && misoriented == 0; }
};

/// Counts the edges of `count` triangles (index triples) by how they are used.
EdgeCounts count_edges(const uint32_t* triangles, uint32_t count);

/// "3 boundary edges (used by one triangle), ..." for an open surface; empty when closed.
std::string open_reason(const EdgeCounts& edges);

}  // namespace volskin
