#include "mesh/volume.h"

namespace volskin {

double volume6_about(const uint32_t* tris, size_t count, const double* pos, const double* o) {
  const double ox = o[0], oy = o[1], oz = o[2];
  double sum = 0;
  for (size_t t = 0; t < count; ++t) {
    const double* a = pos + size_t(tris[t * 3]) * 3;
    const double* b = pos + size_t(tris[t * 3 + 1]) * 3;
    const double* c = pos + size_t(tris[t * 3 + 2]) * 3;
    sum += triple_product(a[0] - ox, a[1] - oy, a[2] - oz, b[0] - ox, b[1] - oy, b[2] - oz, c[0] - ox, c[1] - oy,
                          c[2] - oz);
  }
  return sum;
}

double signed_volume(const uint32_t* tris, size_t count, const double* pos) {
  if (count == 0) return 0;
  // A copy: the origin must not alias a coordinate the sum reads.
  const double* first = pos + size_t(tris[0]) * 3;
  const double o[3] = {first[0], first[1], first[2]};
  return volume6_about(tris, count, pos, o) / 6;
}

}  // namespace volskin
