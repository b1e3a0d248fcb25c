// Base skinning methods: what moves the bind mesh to a frame before the
// volume correction.
//  - Lbs: linear blend skinning, glTF's own formula;
//  - Dqs: dual quaternion skinning (Kavan, Collins, Zara, O'Sullivan, "Geometric
//    skinning with approximate dual quaternion blending", TOG 2008), with the
//    joints' stretch blended linearly and applied first, in bind space;
//  - Cor: skinning with optimized centres of rotation (Le & Hodgins, "Real-time
//    skeletal skinning with optimized centers of rotation", SIGGRAPH 2016), with
//    the same stretch extension; its centres are computed once, on the rest mesh.
// Every method reproduces M_j v exactly (up to rounding) for a vertex bound to a
// single joint j, scale and shear included; they differ only where weights
// blend. Morph targets are applied first, in bind space, as glTF does for LBS.
//
// One-off calls (skin_lbs, skin_dqs, cor_centers + skin_cor) beside the
// Skinner, which precomputes once and skins any number of poses without
// allocating.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"

namespace volskin {

enum class SkinningMethod {
  Lbs,  // linear blend skinning, glTF's own formula
  Dqs,  // dual quaternion skinning (Kavan et al. 2008), stretch blended linearly first
  Cor,  // optimized centres of rotation (Le & Hodgins 2016), same stretch extension
};

struct SkinningOptions {
  SkinningMethod method = SkinningMethod::Lbs;  // the default: README, "Choosing the default"
  double cor_sigma = 0.1;        // width of the weight similarity kernel (Le & Hodgins: 0.1)
  double cor_subdivision = 0.1;  // subdivide triangles until corner weights differ by less than this
  // Slide each centre along the bone (the line through its vertex's two main
  // joints' bind positions) to the vertex's own level: behind a knee the band
  // of similar weights lies at another height than the vertex, and centres off
  // its level fold the thin triangles there (README, Shape).
  bool cor_slide = true;
  unsigned threads = 0;          // for the CoR precompute; 0 = hardware concurrency
};

// In every function below:
//  - `ch`: the character (rest positions, fixed-width influences, morph targets);
//  - `pose`: ch's pose after evaluate_skeleton (pose.h): its joint_matrices
//    (12 per joint) and morph_weights;
//  - `out`: 3 * ch.vertex_count() doubles, written (never read), glTF vertex
//    order: the skinned positions.
// None allocates but cor_centers and the Skinner's constructor and
// make_workspace; skin_dqs and skin_cor build a Skinner per call (a Skinner
// skins many poses without that).

/// Linear blend skinning: p' = (sum_j w_j M_j) (p + sum_t m_t d_t). Throws nothing.
void skin_lbs(const Character& ch, const Pose& pose, double* out);

/// Dual quaternion skinning. Throws nothing.
void skin_dqs(const Character& ch, const Pose& pose, double* out);

/// CoR's rest-time precompute: every vertex's centre of rotation, 3 per
/// vertex, in bind space (a vertex bound to one joint, or sharing no joint
/// pair with any triangle, gets its own rest position). Uses
/// options.cor_sigma, cor_subdivision, cor_slide and threads (the result does
/// not depend on the thread count). Throws OptionError ("skinning.cor_sigma",
/// "skinning.cor_subdivision") when one is not a positive finite number, and
/// InputError when the subdivision would not fit in memory.
std::vector<double> cor_centers(const Character& ch, const SkinningOptions& options = {});

/// Skinning with optimized centres of rotation: `centers` as cor_centers gives
/// them for `ch` (3 * ch.vertex_count() doubles; OptionError("skinning.centers")
/// otherwise).
void skin_cor(const Character& ch, const Pose& pose, const std::vector<double>& centers, double* out);

/// Precomputes what depends only on the rest mesh (the CoR centres), then skins
/// any pose. Holds a reference to `ch`, which must outlive it. Thread-safe:
/// skin() is const; each worker thread uses its own Workspace.
class Skinner {
public:
  /// Cor: computes the centres (options.threads workers). Throws OptionError
  /// ("skinning.cor_sigma", "skinning.cor_subdivision") when one is not a
  /// positive finite number, and InputError when cor_subdivision is so small
  /// that the subdivided triangles would not fit in memory (more than 2^27
  /// sub-triangle-pair entries, 6 GiB).
  Skinner(const Character& ch, const SkinningOptions& options);
  /// Cor with centres computed before (cor_centers, or another Skinner's
  /// centers()): 3 * ch.vertex_count() doubles, else OptionError
  /// ("skinning.centers"); options.method must be Cor (OptionError
  /// "skinning.method").
  Skinner(const Character& ch, const SkinningOptions& options, std::vector<double> centers);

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
  /// skin_lbs(). Equivalent to decompose() then skin_decomposed(). Throws nothing.
  void skin(const Pose& pose, Workspace& ws, double* out) const;

  /// The per-frame, per-joint part of skin(): fills `ws` from pose.joint_matrices.
  void decompose(const Pose& pose, Workspace& ws) const;
  /// The per-vertex part of skin(), from a workspace filled by decompose()
  /// (exposed so that tests can alter the decomposition, e.g. negate a quaternion).
  void skin_decomposed(const Pose& pose, const Workspace& ws, double* out) const;

  /// Cor: the centre of rotation of every vertex, 3 per vertex, in bind space
  /// (as cor_centers). Empty for the other methods.
  const std::vector<double>& centers() const { return centers_; }
  /// Wall-clock seconds the constructor spent on the CoR precompute (0 otherwise).
  double precompute_seconds() const { return precompute_seconds_; }
  /// Cor: how many distinct weight vectors (with two or more joints) had a centre computed.
  size_t center_groups() const { return center_groups_; }
  /// Cor: how many (sub)triangle-joint-pair entries the precompute summed over.
  size_t center_entries() const { return center_entries_; }
  const SkinningOptions& options() const { return options_; }

private:
  void find_main_influences();
  void compute_centers();

  const Character& ch_;
  SkinningOptions options_;
  // Per vertex: the influence slot with the largest weight (the first on ties),
  // with flags for a single joint of weight 1 and for no weight (rig/skinner.h).
  std::vector<uint32_t> main_;
  std::vector<double> centers_;
  double precompute_seconds_ = 0;
  size_t center_groups_ = 0, center_entries_ = 0;
};

}  // namespace volskin
