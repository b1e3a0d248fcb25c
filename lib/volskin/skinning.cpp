#include "volskin/skinning.h"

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

void skin_positions(const Character& ch, const Pose& pose, double* out) {
  for (size_t i = 0; i < ch.instances.size(); ++i) {
    const Instance& inst = ch.instances[i];
    const double* mw = pose.morph_weights.data() + pose.morph_offset[i];
    for (uint32_t lv = 0; lv < inst.vertex_count; ++lv) {
      const uint32_t v = inst.first_vertex + lv;
      const double* rest = ch.rest_positions.data() + size_t(v) * 3;
      double p[3] = {rest[0], rest[1], rest[2]};
      for (int t = 0; t < inst.morph_target_count; ++t) {
        if (mw[t] == 0) continue;
        const double* d = inst.morph_deltas.data() + (size_t(t) * inst.vertex_count + lv) * 3;
        p[0] += mw[t] * d[0];
        p[1] += mw[t] * d[1];
        p[2] += mw[t] * d[2];
      }
      double m[12];
      blended_matrix(ch, pose, v, m);
      double* o = out + size_t(v) * 3;
      o[0] = m[0] * p[0] + m[3] * p[1] + m[6] * p[2] + m[9];
      o[1] = m[1] * p[0] + m[4] * p[1] + m[7] * p[2] + m[10];
      o[2] = m[2] * p[0] + m[5] * p[1] + m[8] * p[2] + m[11];
    }
  }
}

}  // namespace volskin
