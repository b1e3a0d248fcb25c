#include "volskin/volume.h"

namespace volskin {

double volume6_about(const uint32_t* tris, size_t count, const double* pos, const double* o) {
  const double ox = o[0], oy = o[1], oz = o[2];
  double sum = 0;
  for (size_t t = 0; t < count; ++t) {
    const double* a = pos + size_t(tris[t * 3]) * 3;
    const double* b = pos + size_t(tris[t * 3 + 1]) * 3;
    const double* c = pos + size_t(tris[t * 3 + 2]) * 3;
    const double ax = a[0] - ox, ay = a[1] - oy, az = a[2] - oz;
    const double bx = b[0] - ox, by = b[1] - oy, bz = b[2] - oz;
    const double cx = c[0] - ox, cy = c[1] - oy, cz = c[2] - oz;
    sum += ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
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

double component_volume(const Topology& topo, const Component& c, const double* welded) {
  return signed_volume(topo.component_triangles.data() + size_t(c.first_triangle) * 3, c.triangle_count, welded);
}

void joint_determinants(const Character& ch, const Pose& pose, double* dets) {
  for (int j = 0; j < ch.joint_count; ++j) dets[j] = det3(pose.joint_matrices.data() + size_t(j) * 12);
}

std::vector<std::pair<uint32_t, double>> joint_area_shares(const Character& ch, const Topology& topo, size_t ci) {
  const Component& c = topo.components[ci];
  const size_t width = size_t(ch.influences_per_vertex);
  std::vector<double> share(size_t(ch.joint_count), 0.0);
  double area = 0;
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    const uint32_t w = topo.component_vertices[c.first_vertex + k];
    const uint32_t v = topo.representative[w];
    for (size_t i = 0; i < width; ++i)
      share[ch.influence_joints[v * width + i]] += topo.vertex_area[w] * ch.influence_weights[v * width + i];
    area += topo.vertex_area[w];
  }
  std::vector<std::pair<uint32_t, double>> out;
  for (size_t j = 0; j < share.size(); ++j)
    if (share[j] != 0) out.emplace_back(uint32_t(j), share[j] / area);
  if (out.empty() || !(area > 0)) return {};  // no area: the rest volume stands
  return out;
}

}  // namespace volskin
