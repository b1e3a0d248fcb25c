// The normal solver: displacement along the skinned frame's vertex normals,
// u_i = rho_i n_i, the volume constraint linearised and iterated with fresh
// gradients until the residual stops shrinking.
#include <cmath>

#include "correction/corrector_impl.h"
#include "correction/surface_terms.h"

namespace volskin {

CorrectionSkip VolumeCorrector::Impl::solve_normal(const CorrectorPart& part, double target, const Pose& pose,
                                                   double* welded, Workspace& ws, const std::vector<double>& gamma) const {
  const double* o0 = welded + size_t(part.origin_vertex) * 3;
  const double origin[3] = {o0[0], o0[1], o0[2]};
  const double fixed6 = fixed_volume6(part, pose, welded, origin);
  double* n = ws.normal.data();
  double* g = ws.gradient.data();

  // Unit vertex normals of the skinned frame, fixed for the frame.
  free_vertex_normals(part, welded, n);

  // Linearise, solve, move, and repeat with fresh gradients until the residual
  // stops shrinking (rounding level): a few iterations.
  double previous = INFINITY;
  for (int it = 0; it < 30; ++it) {
    const double volume6 = gradient_and_volume6(part, welded, origin, g, fixed6);
    if (it == 0) {
      const CorrectionSkip skip = admissible(volume6 / 6, target);
      if (skip != CorrectionSkip::None) return skip;
    }
    const double residual6 = 6 * target - volume6;
    if (std::abs(residual6) <= 6e-15 * std::abs(target) || std::abs(residual6) >= previous) break;
    previous = std::abs(residual6);
    double norm = 0;
    for (uint32_t w : part.active) {
      const double* gv = g + size_t(w) * 3;
      const double* nv = n + size_t(w) * 3;
      const double d = nv[0] * gv[0] + nv[1] * gv[1] + nv[2] * gv[2];
      norm += gamma[w] * d * d;
    }
    if (!(norm > 0)) return CorrectionSkip::NoFreedom;
    const double lambda = residual6 / norm;
    for (uint32_t w : part.active) {
      const double* gv = g + size_t(w) * 3;
      const double* nv = n + size_t(w) * 3;
      const double rho = lambda * gamma[w] * (nv[0] * gv[0] + nv[1] * gv[1] + nv[2] * gv[2]);
      welded[w * 3] += rho * nv[0];
      welded[w * 3 + 1] += rho * nv[1];
      welded[w * 3 + 2] += rho * nv[2];
    }
  }
  return CorrectionSkip::None;
}

}  // namespace volskin
