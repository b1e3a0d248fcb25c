// Constant-volume correction (after Rohmer 2007): after skinning, move the
// vertices as little as possible, min sum |u_i|^2 / gamma_i subject to
// V(x + u) = V_target, one constraint per closed component, on the welded mesh.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace volskin {

enum class CorrectionMethod {
  None,    // plain skinning
  Axis,    // exact in three passes: x, then y, then z, each a linear problem
  Normal,  // along the vertex normals, linearised and iterated to rounding level
};

enum class Weighting {
  Uniform,  // gamma = 1
  Joint,    // gamma = (1 - w_max^q)^p: vertices near joints move, rigid ones do not
};

/// The volume each closed component is held to.
enum class ReferenceVolume {
  Scaled,      // bind volume (the mesh as stored) scaled by the joints' determinants
  Morphed,     // the same from the bind mesh with the frame's morph weights applied
  Bind,        // the bind volume, whatever the joints do
  FirstFrame,  // the skinned volume of frame 0
};

struct CorrectionOptions {
  CorrectionMethod method = CorrectionMethod::Axis;
  Weighting weighting = Weighting::Joint;
  double p = 2, q = 2;          // joint weighting exponents (README: how they were chosen)
  int smooth_iterations = 0;    // Laplacian smoothing of gamma over the rest mesh
  double max_change = 0.5;      // |dV / V_target| beyond this is refused for that frame
};

/// Checks `options` in library terms. Throws OptionError naming the field
/// ("correction.p", "correction.max_change", ...).
void validate(const CorrectionOptions& options);

/// Why a component was not corrected in a frame.
enum class CorrectionSkip { None, AtTarget, TooLarge, SignFlip, NoFreedom };

/// Everything that depends only on the rest mesh, computed once: gamma per
/// welded vertex, and per closed component the vertices free to move (gamma >
/// 0), the triangles touching them, and closed-form volume terms for the
/// triangles bound rigidly to one joint. A frame then only visits the triangles
/// around the joints: with joint weighting, a small part of the mesh.
/// `ch` and `topo` must outlive the corrector.
class VolumeCorrector {
public:
  VolumeCorrector(const Character& ch, const Topology& topo, const CorrectionOptions& options);
  ~VolumeCorrector();

  /// Scratch buffers for one worker; sized once, reused every frame.
  struct Workspace {
    std::vector<double> gradient;  // 3 per welded vertex
    std::vector<double> normal;    // 3 per welded vertex
  };
  Workspace make_workspace() const;

  /// Moves the welded vertices of closed component `ci` so that its volume is
  /// `target`. `welded`: the skinned frame's welded positions (3 doubles per
  /// welded vertex), updated in place; `pose`: the frame's pose (joint matrices
  /// and morph weights). Returns why nothing was done, or CorrectionSkip::None.
  /// Safe to call from several threads at once with different workspaces.
  CorrectionSkip correct(size_t ci, double target, const Pose& pose, double* welded, Workspace& ws) const;

  /// gamma per welded vertex.
  const std::vector<double>& gamma() const;
  /// Rest-time notes: components whose gamma is zero everywhere (uniform fallback).
  const std::vector<std::string>& warnings() const;
  const CorrectionOptions& options() const;

  struct Impl;

private:
  std::unique_ptr<const Impl> impl_;
};

/// gamma = (1 - w^q)^p for the largest skin weight w of a vertex.
double joint_gamma(double w_max, double p, double q);

}  // namespace volskin
