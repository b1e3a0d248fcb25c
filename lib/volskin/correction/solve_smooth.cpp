// The smooth solver: rho along the skinned frame's normals, minimising
// sum rho_i^2 / gamma_i + mu |L rho|^2 under the volume constraint(s). Each
// constraint's direction is K^-1 b (SmoothSystem, factored at rest: one
// back-substitution per region per frame); the multipliers come from the
// small dense system of the regions; then the exact step along the resulting
// direction solves the cubic V(x + s d) = V_target, so one solve per region
// reaches the target (a second cubic step absorbs the rounding of the first).
#include <algorithm>
#include <cmath>

#include "correction/corrector_impl.h"
#include "correction/surface_terms.h"

namespace volskin {
namespace {

// The root of c0 - target6 + c1 s + c2 s^2 + c3 s^3 nearest s0, by Newton steps.
double cubic_step(const double* c, double target6, double s0) {
  double s = s0;
  for (int it = 0; it < 50; ++it) {
    const double f = ((c[3] * s + c[2]) * s + c[1]) * s + c[0] - target6;
    const double df = (3 * c[3] * s + 2 * c[2]) * s + c[1];
    if (!(std::abs(df) > 0)) break;
    const double step = f / df;
    s -= step;
    if (!(std::abs(step) > 1e-16 * std::abs(s))) break;
  }
  return std::isfinite(s) ? s : s0;
}

// Solves the symmetric positive semidefinite n x n system a x = b (a, b
// overwritten) by Cholesky with dropped pivots: a region whose direction adds
// nothing new (pivot below 1e-12 of the diagonal's largest) gets x = 0.
void solve_dense(double* a, double* b, size_t n, double* x) {
  double largest = 0;
  for (size_t i = 0; i < n; ++i) largest = std::max(largest, a[i * n + i]);
  std::vector<char> dropped(n, 0);
  for (size_t j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (size_t k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 1e-12 * largest)) {
      dropped[j] = 1;
      for (size_t i = j; i < n; ++i) a[i * n + j] = 0;
      continue;
    }
    a[j * n + j] = std::sqrt(d);
    for (size_t i = j + 1; i < n; ++i) {
      double v = a[i * n + j];
      for (size_t k = 0; k < j; ++k) v -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = v / a[j * n + j];
    }
  }
  for (size_t i = 0; i < n; ++i) {  // L y = b
    if (dropped[i]) { b[i] = 0; continue; }
    double v = b[i];
    for (size_t k = 0; k < i; ++k) v -= a[i * n + k] * b[k];
    b[i] = v / a[i * n + i];
  }
  for (size_t i = n; i-- > 0;) {  // L^T x = y
    if (dropped[i]) { x[i] = 0; continue; }
    double v = b[i];
    for (size_t k = i + 1; k < n; ++k) v -= a[k * n + i] * x[k];
    x[i] = v / a[i * n + i];
  }
}

// Jacobi iterations n_i <- normalise(n_i + sum of its neighbours' n), over the
// free vertices (the fixed ones keep theirs): the frame's normals turn sharply
// at a skinning crease, and rho n would carry that roughness into the shape.
// `tmp`: 3 per welded vertex.
void smooth_normals(const SmoothSystem& sys, int iterations, double* n, double* tmp) {
  const std::vector<uint32_t>& free = sys.free();
  for (int it = 0; it < iterations; ++it) {
    for (size_t i = 0; i < free.size(); ++i) {
      double s[3] = {n[free[i] * 3], n[free[i] * 3 + 1], n[free[i] * 3 + 2]};
      for (uint32_t k = sys.neighbour_start()[i]; k < sys.neighbour_start()[i + 1]; ++k) {
        // A fixed neighbour's normal sums only its active triangles: unit length first.
        const double* m = n + sys.neighbours()[k] * 3;
        const double ml = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
        if (ml > 0)
          for (int a = 0; a < 3; ++a) s[a] += m[a] / ml;
      }
      const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
      for (int a = 0; a < 3; ++a) tmp[free[i] * 3 + uint32_t(a)] = len > 0 ? s[a] / len : 0;
    }
    for (uint32_t w : free)
      for (int a = 0; a < 3; ++a) n[w * 3 + uint32_t(a)] = tmp[w * 3 + uint32_t(a)];
  }
}

void face_normal(const double* p, const uint32_t* t, double* n) {
  const double* a = p + size_t(t[0]) * 3;
  const double* b = p + size_t(t[1]) * 3;
  const double* c = p + size_t(t[2]) * 3;
  const double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, f[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = e[1] * f[2] - e[2] * f[1], n[1] = e[2] * f[0] - e[0] * f[2], n[2] = e[0] * f[1] - e[1] * f[0];
}

// Keeps the free vertices and the active triangles' normals of the frame
// before the step (`saved`: 3 per free vertex, then 3 per active triangle).
void save_base(const CorrectorPart& part, const double* welded, double* saved) {
  const std::vector<uint32_t>& free = part.smooth->free();
  for (size_t i = 0; i < free.size(); ++i)
    for (int a = 0; a < 3; ++a) saved[i * 3 + size_t(a)] = welded[free[i] * 3 + uint32_t(a)];
  double* normals = saved + free.size() * 3;
  for (size_t t = 0; t * 3 < part.active_tris.size(); ++t) face_normal(welded, part.active_tris.data() + t * 3, normals + t * 3);
}

// True when the step turned over (normal against the base frame's) more than
// a few of the active triangles -- more than max(2, 1 %): the local bulge
// folds; the positions are then put back. (A sliver or two turning is left:
// widening for them would make the correction jump between frames.)
bool turned_over(const CorrectorPart& part, double* welded, const double* saved) {
  const std::vector<uint32_t>& free = part.smooth->free();
  const double* normals = saved + free.size() * 3;
  const size_t triangles = part.active_tris.size() / 3, allowed = std::max<size_t>(2, triangles / 100);
  size_t count = 0;
  for (size_t t = 0; t < triangles && count <= allowed; ++t) {
    double n[3];
    face_normal(welded, part.active_tris.data() + t * 3, n);
    const double* b = normals + t * 3;
    count += n[0] * b[0] + n[1] * b[1] + n[2] * b[2] < 0;
  }
  const bool flipped = count > allowed;
  if (flipped)
    for (size_t i = 0; i < free.size(); ++i)
      for (int a = 0; a < 3; ++a) welded[free[i] * 3 + uint32_t(a)] = saved[i * 3 + size_t(a)];
  return flipped;
}

}  // namespace

CorrectionSkip VolumeCorrector::Impl::solve_smooth(const CorrectorPart& part, double target, const Pose& pose,
                                                   double* welded, Workspace& ws) const {
  const double* o0 = welded + size_t(part.origin_vertex) * 3;
  const double origin[3] = {o0[0], o0[1], o0[2]};
  const double fixed6 = fixed_volume6(part, pose, welded, origin);
  double* n = ws.normal.data();
  double* g = ws.gradient.data();
  free_vertex_normals(part, welded, n);
  smooth_normals(*part.smooth, options.normal_smoothing, n, ws.gradient.data());
  const double volume6 = gradient_and_volume6(part, welded, origin, g, fixed6);
  const CorrectionSkip skip = admissible(volume6 / 6, target);
  if (skip != CorrectionSkip::None) return skip;

  const std::vector<uint32_t>& free = part.smooth->free();
  const size_t nf = free.size(), nr = part.regions.regions.size();
  double* gn = ws.directions.data();  // the constraint's gradient along the normals
  double* d = gn + nf;                // per region: K^-1 of its part of gn
  double* rho = d + nf * nr;
  double* scratch = rho + nf;
  for (size_t i = 0; i < nf; ++i) {
    const double* gv = g + size_t(free[i]) * 3;
    const double* nv = n + size_t(free[i]) * 3;
    gn[i] = nv[0] * gv[0] + nv[1] * gv[1] + nv[2] * gv[2];
  }
  for (size_t r = 0; r < nr; ++r) {
    double* dr = d + r * nf;
    for (size_t i = 0; i < nf; ++i) dr[i] = part.regions.region_of[i] == r ? gn[i] : 0.0;
    part.smooth->solve(dr, scratch);
  }
  // Each region's share of the deficit, and the multipliers meeting them all:
  // sum_s (b_r . K^-1 b_s) lambda_s = share_r.
  double* gram = ws.dense.data();
  double* share = gram + nr * nr;
  double* lambda = share + nr;
  double* deficit = lambda + nr;
  double* rhs = deficit + nr;
  for (size_t r = 0; r < nr; ++r)
    for (size_t s = 0; s < nr; ++s) {
      double v = 0;
      const double* ds = d + s * nf;
      for (size_t i = 0; i < nf; ++i)
        if (part.regions.region_of[i] == r) v += gn[i] * ds[i];
      gram[r * nr + s] = v;
    }
  const double total6 = 6 * target - volume6;
  if (nr > 1) {
    region_deficits6(part.regions, pose, welded, deficit);
    share_deficit(deficit, nr, total6, 1e-12 * std::abs(6 * target), share);
  } else {
    share[0] = total6;
  }
  for (size_t r = 0; r < nr; ++r) rhs[r] = share[r];
  solve_dense(gram, rhs, nr, lambda);
  for (size_t i = 0; i < nf; ++i) {
    double v = 0;
    for (size_t r = 0; r < nr; ++r) v += lambda[r] * d[r * nf + i];
    rho[i] = v;
  }
  // The direction d = rho n (in ws.gradient, now free), then the exact step.
  double* dir = g;
  for (uint32_t w : part.touched) dir[w * 3] = dir[w * 3 + 1] = dir[w * 3 + 2] = 0;
  bool any = false;
  for (size_t i = 0; i < nf; ++i) {
    const double* nv = n + size_t(free[i]) * 3;
    double* dv = dir + size_t(free[i]) * 3;
    for (int a = 0; a < 3; ++a) dv[a] = rho[i] * nv[a];
    any |= rho[i] != 0;
  }
  if (!any) return CorrectionSkip::NoFreedom;
  save_base(part, welded, ws.saved.data());
  double s = 1;
  for (int pass = 0; pass < 3; ++pass) {
    double c[4];
    volume6_polynomial(part, welded, origin, dir, c);
    c[0] += fixed6;
    if (pass > 0 && std::abs(c[0] - 6 * target) <= 6e-15 * std::abs(target)) break;
    s = cubic_step(c, 6 * target, pass == 0 ? s : 0.0);
    for (uint32_t w : free)
      for (int a = 0; a < 3; ++a) welded[w * 3 + uint32_t(a)] += s * dir[w * 3 + uint32_t(a)];
  }
  if (!turned_over(part, welded, ws.saved.data())) return CorrectionSkip::None;
  // Too much volume for the joint band to take without folding: spread it
  // over the whole part (uniform weighting along the normals).
  const CorrectionSkip wide = solve_normal(*part.wide, target, pose, welded, ws, uniform);
  return wide == CorrectionSkip::None ? CorrectionSkip::Widened : wide;
}

}  // namespace volskin
