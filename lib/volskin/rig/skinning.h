// Linear blend skinning in double precision, the glTF formula:
// p' = (sum_j w_j * globalTransform(joint_j) * inverseBindMatrix_j) * (p + sum_t m_t d_t)
// (morph targets first, in bind space, then the blended skinning matrix).
#pragma once

#include "volskin/character.h"
#include "volskin/pose.h"

namespace volskin {

/// Adds the morph target deltas of local vertex `lv` of `inst`, scaled by
/// `weights` (inst.morph_target_count of them; zero weights skipped), to the
/// bind-space position `p`.
inline void add_morph_deltas(const Instance& inst, const double* weights, uint32_t lv, double* p) {
  for (int t = 0; t < inst.morph_target_count; ++t) {
    if (weights[t] == 0) continue;
    const double* d = inst.morph_deltas.data() + (size_t(t) * inst.vertex_count + lv) * 3;
    p[0] += weights[t] * d[0];
    p[1] += weights[t] * d[1];
    p[2] += weights[t] * d[2];
  }
}

/// The influence slots of vertex v's largest and second-largest weights
/// (0..influences_per_vertex-1); second is influences_per_vertex when the
/// vertex has a single joint.
struct MainInfluences {
  size_t first = 0, second = 0;
};
MainInfluences main_influences(const Character& ch, uint32_t v);

/// Skins every vertex of `ch` with `pose` (after evaluate_skeleton).
/// `out`: 3 * vertex_count doubles, glTF vertex order.
void skin_positions(const Character& ch, const Pose& pose, double* out);

/// The blended 3x4 skinning matrix of vertex `v` (column-major, 12 doubles).
void blended_matrix(const Character& ch, const Pose& pose, uint32_t v, double* m);

/// Maps a world-space displacement `u` of vertex `v` back to bind space, where
/// glTF applies morph targets: d = A^-1 u with A the 3x3 part of the vertex's
/// blended skinning matrix, so that skinning (bind + d) moves the vertex by u.
/// Where A is near-singular (|det A| below 1e-8 of its scale, e.g. a joint
/// scaled to zero) a damped least-squares inverse A^T (A A^T + eps I)^-1 is
/// used instead and the function returns false.
bool bind_space_delta(const Character& ch, const Pose& pose, uint32_t v, const double* u, double* d);

}  // namespace volskin
