// Node hierarchy evaluation and joint skinning matrices.
#include "volskin/pose.h"

namespace volskin {

void evaluate_skeleton(const Character& ch, Pose& p) {
  for (int v : ch.node_order) {
    const Node& node = ch.nodes[size_t(v)];
    const Mat4 local = node.has_matrix ? node.matrix
                                       : compose_trs(p.translation[size_t(v)], p.rotation[size_t(v)], p.scale[size_t(v)]);
    p.global[size_t(v)] = node.parent < 0 ? local : multiply(p.global[size_t(node.parent)], local);
  }
  for (const Skin& skin : ch.skins)
    for (size_t j = 0; j < skin.joints.size(); ++j) {
      const Mat4 m = multiply(p.global[size_t(skin.joints[j])], skin.inverse_bind[j]);
      double* out = p.joint_matrices.data() + (size_t(skin.joint_offset) + j) * 12;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) out[c * 3 + r] = m[c * 4 + r];
    }
}

}  // namespace volskin
