// Base skinning methods beside linear blend skinning (LBS):
//  - Dqs: dual quaternion skinning (Kavan, Collins, Zara, O'Sullivan, "Geometric
//    skinning with approximate dual quaternion blending", TOG 2008), with the
//    joints' stretch blended linearly and applied first, in bind space;
//  - Cor: skinning with optimized centres of rotation (Le & Hodgins, "Real-time
//    skeletal skinning with optimized centers of rotation", SIGGRAPH 2016), with
//    the same stretch extension.
// Every method reproduces M_j v exactly (up to rounding) for a vertex bound to a
// single joint j, scale and shear included; they differ only where weights blend.
// Morph targets are applied first, in bind space, as glTF does for LBS.
#pragma once

#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/skinning.h"

namespace volskin {

/// Precomputes what depends only on the rest mesh (the CoR centres), then skins
/// any pose. Holds a reference to `ch`, which must outlive it. Thread-safe:
/// skin() is const; each worker thread uses its own Workspace.
class Skinner {
public:
  /// Cor: computes the centres (options.threads workers). Throws InputError when
  /// cor_sigma or cor_subdivision is not a positive finite number, or when
  /// cor_subdivision is so small that the subdivided triangles would not fit in
  /// memory (more than 2^27 sub-triangle-pair entries, 6 GiB).
  Skinner(const Character& ch, const SkinningOptions& options);

  /// Per-frame, per-joint decompositions of the skinning matrices M_j = [A_j | t_j]:
  /// A_j = R_j S_j (R_j a rotation, S_j symmetric). One record of kStride doubles
  /// per joint, laid out so that a vertex blends each part with one short loop:
  ///   [kDual, +4)    dual part of the unit dual quaternion, 0.5 * (t_j, 0) * real
  ///   [kReal, +4)    rotation R_j as a unit quaternion (x, y, z, w), w >= 0
  ///   [kStretch, +8) S_j as s00, s11, s22, s01, s02, s12, then two zeros
  ///   [kMatrix, +12) M_j itself, 3x4 column-major (for CoR's LBS(p*))
  /// Sized once by make_workspace(); skin() then allocates nothing.
  struct Workspace {
    static constexpr size_t kDual = 0, kReal = 4, kStretch = 8, kMatrix = 16, kStride = 28;
    std::vector<double> joints;
    // Per joint: the first joint with a bit-identical skinning matrix. A vertex
    // whose joints all share one is moved rigidly, by the LBS arithmetic, so
    // that every method gives LBS's bits there (the rest pose, a rigid limb).
    std::vector<uint32_t> same_as;
    double* joint(size_t j) { return joints.data() + j * kStride; }
    const double* joint(size_t j) const { return joints.data() + j * kStride; }
  };
  Workspace make_workspace() const;

  /// Skins every vertex of the character with `pose` (after evaluate_skeleton).
  /// `out`: 3 * vertex_count doubles, glTF vertex order. Lbs gives exactly
  /// skin_positions(). Equivalent to decompose() then skin_decomposed().
  void skin(const Pose& pose, Workspace& ws, double* out) const;

  /// The per-frame, per-joint part of skin(): fills `ws` from pose.joint_matrices.
  void decompose(const Pose& pose, Workspace& ws) const;
  /// The per-vertex part of skin(), from a workspace filled by decompose()
  /// (exposed so that tests can alter the decomposition, e.g. negate a quaternion).
  void skin_decomposed(const Pose& pose, const Workspace& ws, double* out) const;

  /// Cor: the centre of rotation of every vertex, 3 per vertex, in bind space
  /// (a vertex bound to one joint, or sharing no joint pair with any triangle,
  /// gets its own rest position). Empty for the other methods.
  const std::vector<double>& centers() const { return centers_; }
  /// Wall-clock seconds the constructor spent on the CoR precompute (0 otherwise).
  double precompute_seconds() const { return precompute_seconds_; }
  /// Cor: how many distinct weight vectors (with two or more joints) had a centre computed.
  size_t center_groups() const { return center_groups_; }
  /// Cor: how many (sub)triangle-joint-pair entries the precompute summed over.
  size_t center_entries() const { return center_entries_; }
  const SkinningOptions& options() const { return options_; }

private:
  void compute_centers();

  const Character& ch_;
  SkinningOptions options_;
  // Per vertex: the influence slot with the largest weight (the first on ties),
  // with flags for a single joint of weight 1 and for no weight (skinner.cpp).
  std::vector<uint32_t> main_;
  std::vector<double> centers_;
  double precompute_seconds_ = 0;
  size_t center_groups_ = 0, center_entries_ = 0;
};

/// Polar decomposition of a 3x3 matrix `a` (column-major): a = r * s with `r` a
/// proper rotation (det +1) and `s` symmetric (both column-major 3x3): by
/// Higham's scaled Newton iteration where det a > 0 and a is well conditioned
/// (the usual case, several times faster), else from a one-sided Jacobi SVD
/// a = U diag(sigma) V^T.
///  - det a > 0: s is positive definite (the usual polar decomposition);
///  - det a < 0 (a reflection): r is the rotation closest to a and s carries the
///    reflection as a negative eigenvalue along its smallest singular direction;
///  - a singular or near-singular: r is still a rotation (completed by cross
///    products where singular vectors vanish) and s is positive semidefinite.
/// In every case r * s = a up to rounding. Returns false when a is not finite
/// (then r = I, s = 0).
bool polar_decomposition(const double* a, double* r, double* s);

}  // namespace volskin
