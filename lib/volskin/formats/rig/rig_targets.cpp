#include "formats/rig/rig_targets.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace volskin {
namespace {

uint64_t mix(uint64_t h, uint64_t v) { return (h ^ v) * 0x100000001b3ull; }

uint64_t hash_span(const RigFrameDeltas& f, size_t lo, size_t hi, uint32_t first) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = lo; i < hi; ++i) {
    h = mix(h, f.vertex[i] - first);
    uint32_t bits[3];
    std::memcpy(bits, &f.delta[i * 3], sizeof bits);
    h = mix(mix(mix(h, bits[0]), bits[1]), bits[2]);
  }
  return h;
}

bool same_span(const RigFrameDeltas& a, size_t alo, size_t ahi, const RigFrameDeltas& b, size_t blo, size_t bhi) {
  if (ahi - alo != bhi - blo) return false;
  return std::equal(a.vertex.begin() + long(alo), a.vertex.begin() + long(ahi), b.vertex.begin() + long(blo)) &&
         std::equal(a.delta.begin() + long(alo * 3), a.delta.begin() + long(ahi * 3), b.delta.begin() + long(blo * 3));
}

}  // namespace

void vertex_span(const RigFrameDeltas& f, uint32_t first, uint32_t count, size_t& lo, size_t& hi) {
  const auto l = std::lower_bound(f.vertex.begin(), f.vertex.end(), first);
  const auto h = std::lower_bound(l, f.vertex.end(), first + count);
  lo = size_t(l - f.vertex.begin());
  hi = size_t(h - f.vertex.begin());
}

std::vector<InstanceTargets> distinct_targets(const Character& ch, const std::vector<RigFrameDeltas>& frames) {
  std::vector<InstanceTargets> out(ch.instances.size());
  for (size_t i = 0; i < ch.instances.size(); ++i) {
    const Instance& inst = ch.instances[i];
    InstanceTargets& t = out[i];
    t.of_frame.assign(frames.size(), -1);
    std::unordered_multimap<uint64_t, int> seen;
    for (size_t k = 0; k < frames.size(); ++k) {
      size_t lo, hi;
      vertex_span(frames[k], inst.first_vertex, inst.vertex_count, lo, hi);
      if (lo == hi) continue;  // nothing to correct on this node
      const uint64_t h = hash_span(frames[k], lo, hi, inst.first_vertex);
      const auto [b, e] = seen.equal_range(h);
      for (auto it = b; it != e && t.of_frame[k] < 0; ++it) {
        const RigFrameDeltas& other = frames[t.frame[size_t(it->second)]];
        size_t olo, ohi;
        vertex_span(other, inst.first_vertex, inst.vertex_count, olo, ohi);
        if (same_span(frames[k], lo, hi, other, olo, ohi)) t.of_frame[k] = it->second;
      }
      if (t.of_frame[k] >= 0) continue;
      t.of_frame[k] = int(t.frame.size());
      seen.emplace(h, t.of_frame[k]);
      t.frame.push_back(k);
    }
  }
  return out;
}

}  // namespace volskin
