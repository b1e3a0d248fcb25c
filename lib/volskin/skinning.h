// Linear blend skinning in double precision, the glTF formula:
// p' = (sum_j w_j * globalTransform(joint_j) * inverseBindMatrix_j) * (p + sum_t m_t d_t)
// (morph targets first, in bind space, then the blended skinning matrix).
#pragma once

#include "volskin/character.h"
#include "volskin/pose.h"

namespace volskin {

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
