// The normal solver: displacement along the skinned frame's vertex normals,
// u_i = rho_i n_i, the volume constraint linearised and iterated with fresh
// gradients until the residual stops shrinking.
#include <cmath>

#include "correction/corrector_impl.h"
#include "mesh/normals.h"
#include "mesh/volume.h"

namespace volskin {

CorrectionSkip VolumeCorrector::Impl::solve_normal(const CorrectorPart& part, double target, const Pose& pose, double* welded,
                                                     Workspace& ws) const {
  const uint32_t* tris = part.active_tris.data();
  const size_t count = part.active_tris.size() / 3;
  const double* o0 = welded + size_t(part.origin_vertex) * 3;
  const double origin[3] = {o0[0], o0[1], o0[2]};
  const double fixed6 = fixed_volume6(part, pose, welded, origin);
  double* n = ws.normal.data();
  double* g = ws.gradient.data();

  // Unit vertex normals of the skinned frame (area-weighted): every triangle
  // around a free vertex is in active_tris.
  for (uint32_t w : part.touched) n[w * 3] = n[w * 3 + 1] = n[w * 3 + 2] = 0;
  add_face_normals(tris, count, welded, nullptr, n);
  for (uint32_t w : part.active) {
    double* nv = n + size_t(w) * 3;
    const double len = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    if (len > 0) nv[0] /= len, nv[1] /= len, nv[2] /= len;
  }

  // Linearise, solve, move, and repeat with fresh gradients until the residual
  // stops shrinking (rounding level): a few iterations.
  double previous = INFINITY;
  for (int it = 0; it < 30; ++it) {
    for (uint32_t w : part.touched) g[w * 3] = g[w * 3 + 1] = g[w * 3 + 2] = 0;
    // Full gradient 6 v_i = 6 (V^YZ_i, V^XZ_i, V^XY_i) and 6 x the volume.
    double volume6 = fixed6;
    for (size_t t = 0; t < count; ++t) {
      const uint32_t idx[3] = {tris[t * 3], tris[t * 3 + 1], tris[t * 3 + 2]};
      double p[3][3];
      for (int e = 0; e < 3; ++e)
        for (int a = 0; a < 3; ++a) p[e][a] = welded[idx[e] * 3 + uint32_t(a)] - origin[a];
      for (int e = 0; e < 3; ++e) {
        const double* pj = p[(e + 1) % 3];
        const double* pk = p[(e + 2) % 3];
        double* gv = g + size_t(idx[e]) * 3;
        gv[0] += pj[1] * pk[2] - pj[2] * pk[1];
        gv[1] += pj[2] * pk[0] - pj[0] * pk[2];
        gv[2] += pj[0] * pk[1] - pj[1] * pk[0];
      }
      volume6 += triple_product(p[0][0], p[0][1], p[0][2], p[1][0], p[1][1], p[1][2], p[2][0], p[2][1], p[2][2]);
    }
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
