// Constant-volume correction (after Rohmer 2007): after skinning, move the
// vertices as little as possible, min sum |u_i|^2 / gamma_i subject to
// V(x + u) = V_target, one constraint per closed component, on the welded mesh.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"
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
  double p = 1, q = 2;          // joint weighting exponents (see README for how they were chosen)
  int smooth_iterations = 0;    // Laplacian smoothing of gamma over the rest mesh
  double max_change = 0.5;      // |dV / V_target| beyond this is refused for that frame
};

/// Why a component was not corrected in a frame.
enum class CorrectionSkip { None, AtTarget, TooLarge, SignFlip, NoFreedom };

/// Everything that depends only on the rest mesh (gamma per welded vertex),
/// computed once; correct() is then called per frame with caller-owned scratch.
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
  /// `target`. `welded`: 3 doubles per welded vertex, updated in place.
  /// Returns why nothing was done, or CorrectionSkip::None.
  CorrectionSkip correct(size_t ci, double target, double* welded, Workspace& ws) const;

  const std::vector<double>& gamma() const { return gamma_; }
  /// Rest-time notes: components whose gamma is zero everywhere (uniform fallback).
  const std::vector<std::string>& warnings() const { return warnings_; }
  const CorrectionOptions& options() const { return options_; }

private:
  CorrectionSkip correct_axis(const Component& c, double target, double* welded, Workspace& ws) const;
  CorrectionSkip correct_normal(const Component& c, double target, double* welded, Workspace& ws) const;

  const Topology& topo_;
  CorrectionOptions options_;
  std::vector<double> gamma_;  // per welded vertex
  std::vector<std::string> warnings_;
};

/// gamma = (1 - w^q)^p for the largest skin weight w of a vertex.
double joint_gamma(double w_max, double p, double q);

/// Volume gradient of the triangles (welded triples) along `axis` (0 x, 1 y,
/// 2 z): g_i = dV/dx_i, which depends only on the other two coordinates.
/// Accumulated into `g` (one double per welded vertex, zeroed by the caller),
/// with coordinates relative to `origin`; then V = <g, x - origin> exactly.
void axis_gradient(const uint32_t* triangles, size_t count, const double* positions, const double* origin,
                     int axis, double* g);

}  // namespace volskin
