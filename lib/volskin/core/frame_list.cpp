#include "core/frame_list.h"

namespace volskin {

std::string frame_list(const std::vector<size_t>& ks) {
  std::string s = ks.size() == 1 ? "frame " : "frames ";
  size_t shown = 0;
  for (size_t i = 0; i < ks.size(); ++i) {
    size_t j = i;
    while (j + 1 < ks.size() && ks[j + 1] == ks[j] + 1) ++j;
    if (shown++ == 8) return s + ", ...";
    if (shown > 1) s += ", ";
    s += std::to_string(ks[i]);
    if (j > i) {
      s += '-';
      s += std::to_string(ks[j]);
    }
    i = j;
  }
  return s;
}

}  // namespace volskin
