// Exact welding: vertices are merged when their positions are bit-identical
// (+0 and -0 alike), never when merely near. glTF splits vertices at UV and
// normal seams with exactly repeated positions, so this recovers the surface.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace volskin {

/// The exact bit pattern of a coordinate, -0 folded onto +0.
inline uint64_t exact_bits(double x) {
  if (x == 0) x = 0;
  uint64_t u;
  std::memcpy(&u, &x, 8);
  return u;
}

/// A hash key of up to four exact numbers.
struct ExactKey {
  uint64_t v[4];
  bool operator==(const ExactKey& o) const {
    return v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2] && v[3] == o.v[3];
  }
};
struct ExactKeyHash {
  size_t operator()(const ExactKey& k) const {
    uint64_t h = 0x243F6A8885A308D3ull;
    for (uint64_t x : k.v) h = (h ^ x) * 0x9E3779B97F4A7C15ull + (h >> 29);
    return size_t(h);
  }
};

/// Welds vertices [first, last) of `positions` (3 doubles each) among
/// themselves: weld[v] gets the welded id (numbered from representative.size()
/// on entry, in order of first appearance), representative[] the first vertex
/// of each new welded id. `weld` must have room for vertex `last - 1`.
void weld_exact(const double* positions, uint32_t first, uint32_t last, std::vector<uint32_t>& weld,
                std::vector<uint32_t>& representative);

}  // namespace volskin
