#include "rig/skinning.h"

#include <algorithm>
#include <cmath>

namespace volskin {

void blended_matrix(const Character& ch, const Pose& pose, uint32_t v, double* m) {
  const size_t width = size_t(ch.influences_per_vertex);
  const uint32_t* joints = ch.influence_joints.data() + size_t(v) * width;
  const double* weights = ch.influence_weights.data() + size_t(v) * width;
  for (int i = 0; i < 12; ++i) m[i] = 0;
  for (size_t k = 0; k < width; ++k) {
    const double w = weights[k];
    if (w == 0) continue;
    const double* jm = pose.joint_matrices.data() + size_t(joints[k]) * 12;
    for (int i = 0; i < 12; ++i) m[i] += w * jm[i];
  }
}

namespace {

// Solves a x = b for a 3x3 column-major `a` with determinant `det`: the rows of
// a^-1 are the cross products of its columns, over det.
void solve3(const double* a, double det, const double* b, double* x) {
  const Vec3 c0{a[0], a[1], a[2]}, c1{a[3], a[4], a[5]}, c2{a[6], a[7], a[8]};
  const Vec3 bb{b[0], b[1], b[2]};
  x[0] = dot(cross(c1, c2), bb) / det;
  x[1] = dot(cross(c2, c0), bb) / det;
  x[2] = dot(cross(c0, c1), bb) / det;
}

}  // namespace

bool bind_space_delta(const Character& ch, const Pose& pose, uint32_t v, const double* u, double* d) {
  double m[12];
  blended_matrix(ch, pose, v, m);
  const double det = det3(m);
  double scale = 0;
  for (int i = 0; i < 9; ++i) scale = std::max(scale, std::abs(m[i]));
  if (std::abs(det) > 1e-8 * scale * scale * scale && std::isfinite(det)) {
    solve3(m, det, u, d);
    return true;
  }
  // Damped least squares: d = A^T (A A^T + eps I)^-1 u.
  const double eps = 1e-12 * std::max(scale * scale, 1e-300);
  double aat[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += m[k * 3 + r] * m[k * 3 + c];
      aat[c * 3 + r] = s + (r == c ? eps : 0);
    }
  double y[3];
  solve3(aat, det3(aat), u, y);
  for (int r = 0; r < 3; ++r) d[r] = m[r * 3] * y[0] + m[r * 3 + 1] * y[1] + m[r * 3 + 2] * y[2];
  if (!(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]))) d[0] = d[1] = d[2] = 0;
  return false;
}

void skin_positions(const Character& ch, const Pose& pose, double* out) {
  for (size_t i = 0; i < ch.instances.size(); ++i) {
    const Instance& inst = ch.instances[i];
    const double* mw = pose.morph_weights.data() + pose.morph_offset[i];
    for (uint32_t lv = 0; lv < inst.vertex_count; ++lv) {
      const uint32_t v = inst.first_vertex + lv;
      const double* rest = ch.rest_positions.data() + size_t(v) * 3;
      double p[3] = {rest[0], rest[1], rest[2]};
      add_morph_deltas(inst, mw, lv, p);
      double m[12];
      blended_matrix(ch, pose, v, m);
      double* o = out + size_t(v) * 3;
      o[0] = m[0] * p[0] + m[3] * p[1] + m[6] * p[2] + m[9];
      o[1] = m[1] * p[0] + m[4] * p[1] + m[7] * p[2] + m[10];
      o[2] = m[2] * p[0] + m[5] * p[1] + m[8] * p[2] + m[11];
    }
  }
}

MainInfluences main_influences(const Character& ch, uint32_t v) {
  const size_t width = size_t(ch.influences_per_vertex);
  const double* w = ch.influence_weights.data() + size_t(v) * width;
  MainInfluences m{0, width};
  for (size_t k = 1; k < width; ++k)
    if (w[k] > w[m.first]) m.first = k;
  for (size_t k = 0; k < width; ++k)
    if (k != m.first && w[k] > 0 && (m.second == width || w[k] > w[m.second])) m.second = k;
  return m;
}

}  // namespace volskin
