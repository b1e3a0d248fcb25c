#include "mesh/weld.h"

#include <unordered_map>

namespace volskin {

void weld_exact(const double* positions, uint32_t first, uint32_t last, std::vector<uint32_t>& weld,
                std::vector<uint32_t>& representative) {
  std::unordered_map<ExactKey, uint32_t, ExactKeyHash> seen;
  seen.reserve(last - first);
  for (uint32_t v = first; v < last; ++v) {
    const double* p = positions + size_t(v) * 3;
    const auto ins =
        seen.emplace(ExactKey{{exact_bits(p[0]), exact_bits(p[1]), exact_bits(p[2]), 0}}, uint32_t(representative.size()));
    if (ins.second) representative.push_back(v);
    weld[v] = ins.first->second;
  }
}

}  // namespace volskin
