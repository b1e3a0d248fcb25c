#include "mesh/normals.h"

#include <algorithm>
#include <cmath>

#include "volskin/math.h"
#include "volskin/topology.h"

namespace volskin {

void add_face_normals(const uint32_t* tris, size_t count, const double* pos, const uint32_t* slot, double* acc) {
  for (size_t t = 0; t < count; ++t) {
    const uint32_t i0 = tris[t * 3], i1 = tris[t * 3 + 1], i2 = tris[t * 3 + 2];
    const double* a = pos + size_t(i0) * 3;
    const double* b = pos + size_t(i1) * 3;
    const double* c = pos + size_t(i2) * 3;
    const Vec3 n = cross(Vec3{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, Vec3{c[0] - a[0], c[1] - a[1], c[2] - a[2]});
    for (uint32_t i : {i0, i1, i2}) {
      double* g = acc + size_t(slot ? slot[i] : i) * 3;
      g[0] += n.x, g[1] += n.y, g[2] += n.z;
    }
  }
}

void compute_vertex_normals(const Topology& topo, const uint32_t* tris, size_t nt, const double* pos,
                            std::vector<double>& acc, double* normals) {
  acc.resize(size_t(topo.normal_group_count) * 3);
  std::fill(acc.begin(), acc.end(), 0.0);
  add_face_normals(tris, nt, pos, topo.normal_group.data(), acc.data());
  const size_t nv = topo.weld.size();
  for (size_t v = 0; v < nv; ++v) {
    const double* g = acc.data() + size_t(topo.normal_group[v]) * 3;
    const double len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double* o = normals + v * 3;
    if (len > 0 && std::isfinite(len)) o[0] = g[0] / len, o[1] = g[1] / len, o[2] = g[2] / len;
    else o[0] = o[1] = o[2] = 0;
  }
}

}  // namespace volskin
