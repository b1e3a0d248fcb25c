// Constant-volume correction (after Rohmer 2007): after skinning, move the
// vertices as little as possible, min sum |u_i|^2 / gamma_i subject to
// V(x + u) = V_target, one constraint per closed component, on the welded mesh.
#pragma once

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

struct CorrectionOptions {
  CorrectionMethod method = CorrectionMethod::Axis;
  Weighting weighting = Weighting::Joint;
  double p = 2, q = 2;          // joint weighting exponents (README: how they were chosen)
  int smooth_iterations = 0;    // Laplacian smoothing of gamma over the rest mesh
  double max_change = 0.5;      // |dV / V_target| beyond this is refused for that frame
};

/// Why a component was not corrected in a frame.
enum class CorrectionSkip { None, AtTarget, TooLarge, SignFlip, NoFreedom };

/// Everything that depends only on the rest mesh, computed once: gamma per
/// welded vertex, and per closed component the vertices free to move (gamma >
/// 0), the triangles touching them, and closed-form volume terms for the
/// triangles bound rigidly to one joint. A frame then only visits the triangles
/// around the joints: with joint weighting, a small part of the mesh.
class VolumeCorrector {
public:
  VolumeCorrector(const Character& ch, const Topology& topo, const CorrectionOptions& options);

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
  CorrectionSkip correct(size_t ci, double target, const Pose& pose, double* welded, Workspace& ws) const;

  const std::vector<double>& gamma() const { return gamma_; }
  /// Rest-time notes: components whose gamma is zero everywhere (uniform fallback).
  const std::vector<std::string>& warnings() const { return warnings_; }
  const CorrectionOptions& options() const { return options_; }

private:
  struct RigidGroup {
    uint32_t joint;
    double s0;    // sum over its triangles of det[p1, p2, p3] (rest, relative to origin_rest)
    double n[3];  // sum of p1 x p2 + p2 x p3 + p3 x p1
  };
  struct Part {
    int instance = -1;
    uint32_t origin_vertex = 0;          // welded id whose position is the frame's origin
    double origin_rest[3] = {0, 0, 0};
    std::vector<uint32_t> active;        // welded ids with gamma > 0
    std::vector<uint32_t> touched;       // welded ids of active_tris
    std::vector<uint32_t> active_tris;   // triangles with an active corner
    std::vector<uint32_t> fixed_tris;    // other triangles not bound to one single joint
    std::vector<uint32_t> rigid_tris;    // triangles bound wholly to one joint (explicit fallback)
    std::vector<RigidGroup> rigid;
  };

  CorrectionSkip admissible(double current, double target) const;
  double fixed_volume6(const Part& part, const Pose& pose, const double* welded, const double* origin) const;
  CorrectionSkip correct_axis(const Part& part, double target, const Pose& pose, double* welded, Workspace& ws) const;
  CorrectionSkip correct_normal(const Part& part, double target, const Pose& pose, double* welded, Workspace& ws) const;

  const Character& ch_;
  const Topology& topo_;
  CorrectionOptions options_;
  std::vector<double> gamma_;   // per welded vertex
  std::vector<Part> parts_;     // per component (empty for open ones)
  std::vector<std::string> warnings_;
};

/// gamma = (1 - w^q)^p for the largest skin weight w of a vertex.
double joint_gamma(double w_max, double p, double q);

}  // namespace volskin
