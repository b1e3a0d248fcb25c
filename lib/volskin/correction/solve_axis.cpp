// The axis solver: V = 1/6 sum p1 . (p2 x p3) is linear in the x coordinates
// with y and z fixed, so moving x along gamma * dV/dx meets a volume exactly;
// x, then y, then z each take a share.
#include <cmath>

#include "correction/corrector_impl.h"

namespace volskin {
namespace {

// One pass over `tris` for `axis` (a) with the other two coordinates (b, c):
// g_i += 6 dV/da_i, and returns 6 x the triangles' volume (det is linear in the
// a-coordinates: 6 vol = sum over corners of a_i * its g contribution).
double axis_pass(const uint32_t* tris, size_t count, const double* pos, const double* o, int axis, double* g) {
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  double vol = 0;
  for (size_t t = 0; t < count; ++t) {
    const uint32_t i = tris[t * 3], j = tris[t * 3 + 1], k = tris[t * 3 + 2];
    const double* pi = pos + size_t(i) * 3;
    const double* pj = pos + size_t(j) * 3;
    const double* pk = pos + size_t(k) * 3;
    const double bi = pi[b] - o[b], ci = pi[c] - o[c];
    const double bj = pj[b] - o[b], cj = pj[c] - o[c];
    const double bk = pk[b] - o[b], ck = pk[c] - o[c];
    const double gi = bj * ck - cj * bk, gj = bk * ci - ck * bi, gk = bi * cj - ci * bj;
    g[i] += gi;
    g[j] += gj;
    g[k] += gk;
    vol += (pi[axis] - o[axis]) * gi + (pj[axis] - o[axis]) * gj + (pk[axis] - o[axis]) * gk;
  }
  return vol;
}

}  // namespace

CorrectionSkip VolumeCorrector::Impl::solve_axis(const CorrectorPart& part, double target, const Pose& pose, double* welded,
                                                   Workspace& ws) const {
  const double* o0 = welded + size_t(part.origin_vertex) * 3;
  const double origin[3] = {o0[0], o0[1], o0[2]};  // copied: the vertex itself may move
  // Triangles away from the free vertices never move: their volume is fixed for the frame.
  const double fixed6 = fixed_volume6(part, pose, welded, origin);
  const double target6 = 6 * target;
  double* g = ws.gradient.data();
  // x, then y, then z. An axis along which no free vertex can change the volume
  // (a straight cylinder along x has no x-gradient on its sides) passes its
  // share on; a fourth to sixth pass only runs if such an axis left a residual.
  bool moved = false;
  for (int pass = 0; pass < 6; ++pass) {
    const int axis = pass % 3;
    for (uint32_t w : part.touched) g[w] = 0;
    const double volume6 = fixed6 + axis_pass(part.active_tris.data(), part.active_tris.size() / 3, welded, origin, axis, g);
    const CorrectionSkip state = admissible(volume6 / 6, target);
    if (pass == 0 && state != CorrectionSkip::None) return state;
    if (pass >= 3 && state == CorrectionSkip::AtTarget) break;
    double norm = 0;
    for (uint32_t w : part.active) norm += gamma[w] * g[w] * g[w];
    if (!(norm > 0)) continue;
    // V is linear in this axis (gradient g / 6), so u = lambda gamma g meets
    // the share exactly: dV/3, then half of what is left, then all of it, so
    // the rounding of earlier passes is absorbed.
    const double lambda = (target6 - volume6) / double(pass < 3 ? 3 - axis : 1) / norm;
    for (uint32_t w : part.active) welded[w * 3 + uint32_t(axis)] += lambda * gamma[w] * g[w];
    moved = true;
  }
  return moved ? CorrectionSkip::None : CorrectionSkip::NoFreedom;
}

}  // namespace volskin
