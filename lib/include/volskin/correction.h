// Constant-volume correction (after Rohmer 2007): after skinning, move the
// vertices as little as possible, min sum |u_i|^2 / gamma_i subject to
// V(x + u) = V_target, one constraint per closed component, on the welded mesh.
#pragma once

#include <cmath>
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
  Smooth,  // along the normals, min sum rho^2 / gamma + mu |L rho|^2 (a sparse system factored at rest)
};

/// Which volumes are held (CorrectionMethod::Smooth).
enum class VolumeConstraint {
  Part,    // one constraint per closed part
  Region,  // per joint region of a part, its share of the part's exact deficit (correction/joint_regions.h)
};

enum class Weighting {
  Uniform,             // gamma = 1
  Joint,               // gamma = (1 - w_max^q)^p: vertices near joints move, rigid ones do not
  Attribute,           // gamma painted per vertex (CorrectionOptions::gamma_attribute), clamped to [0, 1]
  JointTimesAttribute, // the joint weighting times the painted value
};

/// The volume each closed component is held to.
enum class ReferenceVolume {
  Scaled,      // bind volume (the mesh as stored) scaled by the joints' determinants
  Morphed,     // the same from the bind mesh with the frame's morph weights applied
  Bind,        // the bind volume, whatever the joints do
  FirstFrame,  // the skinned volume of frame 0
};

/// Where the two sides of a bent joint meet (CorrectionMethod::Smooth).
enum class ContactMode {
  Off,    // no contact
  Spare,  // a vertex nearing its joint's bisecting plane takes less of the correction, none a twentieth of a bone closer
  Plane,  // also: one that crossed the plane is put back on it before the solve
};

struct CorrectionOptions {
  CorrectionMethod method = CorrectionMethod::Smooth;  // the default: README, "Choosing the default"
  Weighting weighting = Weighting::Joint;
  double p = 2, q = 2;          // joint weighting exponents (README: how they were chosen)
  int smooth_iterations = 0;    // Laplacian smoothing of gamma over the rest mesh
  double max_change = 0.5;      // |dV / V_target| beyond this is refused for that frame
  double mu = 10;               // Smooth: weight of the Laplacian term (README: how it was chosen)
  int normal_smoothing = 0;     // Smooth: Jacobi iterations smoothing the displacement directions
  // Attribute weightings: the painted attribute, e.g. "_VOLSKIN_GAMMA" or
  // "COLOR_0.r" (gltf/vertex_scalar.h); primitives without it count as 1.
  std::string gamma_attribute = "_VOLSKIN_GAMMA";
  VolumeConstraint constraint = VolumeConstraint::Part;  // Smooth: per part or per joint region
  // Smooth: the correction follows the bend: each free vertex's share scaled by
  // 1 - cos of the relative rotation of its two main joints in the frame
  // (correction/bend.h), so a blended region that did not bend takes none.
  bool follow_bend = false;
  // Smooth: a free vertex's share scaled by (its 1-ring area now / at rest)^2,
  // at most 1: the squeezed inside of a bend (the back of a knee) takes less,
  // so the restored volume bulges out of the sides rather than into the crease.
  bool spare_creases = true;  // the default: fewer folds behind bent knees (README, Shape)
  // Smooth: contact at bent joints (correction/contact.h), the bisecting plane
  // of a free vertex's two main joints (parent and child on a chain).
  ContactMode contact = ContactMode::Spare;  // the default: fewer folds and crossings (README, Shape)
};

/// Checks `options` in library terms. Throws OptionError naming the field
/// ("correction.p", "correction.max_change", ...).
void validate(const CorrectionOptions& options);

/// Why a component was not corrected in a frame.
/// Widened: corrected, but partly over the whole part with uniform weighting,
/// because the local correction would have folded triangles (Smooth): the
/// joint band keeps the largest share it takes without folding, the rest is
/// spread over the part.
enum class CorrectionSkip { None, AtTarget, TooLarge, SignFlip, NoFreedom, Widened };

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
    std::vector<double> directions;  // Smooth: free vertices x (regions + 1)
    std::vector<double> dense;       // Smooth: the regions' small systems
    std::vector<double> saved;       // Smooth: the free vertices before the step, and the base triangle normals
    std::vector<uint32_t> order;     // Smooth: the regions' pivot order
  };
  Workspace make_workspace() const;

  /// Moves the welded vertices of closed component `ci` so that its volume is
  /// `target`. `welded`: the skinned frame's welded positions (3 doubles per
  /// welded vertex), updated in place; `pose`: the frame's pose (joint matrices
  /// and morph weights). Returns why nothing was done, or CorrectionSkip::None.
  /// `measured`: the caller's own measure of the skinned volume (NaN: none);
  /// within rounding (1e-14) of the target it is left alone, so that a frame
  /// already at its target, as the caller reports it, moves nothing.
  /// Safe to call from several threads at once with different workspaces.
  CorrectionSkip correct(size_t ci, double target, const Pose& pose, double* welded, Workspace& ws,
                         double measured = NAN) const;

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
