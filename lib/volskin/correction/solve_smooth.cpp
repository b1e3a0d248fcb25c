// The smooth solver: rho along the skinned frame's normals, minimising
// sum rho_i^2 / gamma_i + mu |L rho|^2 under the volume constraint(s). Each
// constraint's direction is K^-1 b (SmoothSystem, factored at rest: one
// back-substitution per region per frame); the multipliers come from the
// small dense system of the regions; then the exact step along the resulting
// direction solves the cubic V(x + s d) = V_target, so one solve per region
// reaches the target (a second cubic step absorbs the rounding of the first).
#include <algorithm>
#include <cmath>

#include "correction/bend.h"
#include "correction/contact.h"
#include "correction/corrector_impl.h"
#include "correction/small_solves.h"
#include "correction/surface_terms.h"
#include "mesh/volume.h"

namespace volskin {
namespace {

constexpr double kRidge = 1e-3;
constexpr double kCreaseExponent = 2;  // 4 and 8 fold less but pop more (README, Shape)
constexpr int kBendSmoothing = 4;  // Jacobi steps spreading the bend over the free vertices
constexpr double kTurnCosine = 0.5;  // a step may turn a triangle by up to 60 degrees
constexpr double kDegenerate = 1e-4;  // a base normal below 1 % of the step's length: collapsed
constexpr int kShareBisections = 10;  // the band's share of a deficit it cannot take whole, to 1/1024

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

// True when the step turned more than a few of the active triangles -- more
// than max(2, 1 %) -- by over 60 degrees from the base frame's normal, or
// moved one whose base normal is degenerate (a collapsed LBS twist: its turn
// cannot be judged): the local bulge folds. (A sliver or two turning is left:
// a share of the band for them would make the correction flicker.) 60 rather
// than 90 degrees: a triangle the step turns by 80 already faces away from
// where the skinning's rotations say it should (the shape table's inversions).
bool turned_over(const CorrectorPart& part, const double* welded, const double* saved) {
  const std::vector<uint32_t>& free = part.smooth->free();
  const double* normals = saved + free.size() * 3;
  const size_t triangles = part.active_tris.size() / 3, allowed = std::max<size_t>(2, triangles / 100);
  size_t count = 0;
  for (size_t t = 0; t < triangles && count <= allowed; ++t) {
    double n[3];
    face_normal(welded, part.active_tris.data() + t * 3, n);
    const double* b = normals + t * 3;
    const double d = n[0] * b[0] + n[1] * b[1] + n[2] * b[2];
    const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2], bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
    count += d < kTurnCosine * std::sqrt(nn * bb) || bb < kDegenerate * nn;
  }
  return count > allowed;
}

// Puts the free vertices back where save_base found them.
void restore_base(const CorrectorPart& part, double* welded, const double* saved) {
  const std::vector<uint32_t>& free = part.smooth->free();
  for (size_t i = 0; i < free.size(); ++i)
    for (int a = 0; a < 3; ++a) welded[free[i] * 3 + uint32_t(a)] = saved[i * 3 + size_t(a)];
}

// The frame's views into the workspace (sizes: VolumeCorrector::make_workspace).
struct SmoothFrame {
  double *gn, *d, *rho, *scratch, *beta, *beta_tmp, *area, *contact, *rows;  // per free vertex (d, rows: per region too)
  double *gram, *share, *lambda, *deficit, *centres, *pair_beta, *planes;  // the regions' small system, bend, contact
};

SmoothFrame frame_views(VolumeCorrector::Workspace& ws, size_t nf, size_t nr, size_t pairs) {
  SmoothFrame f;
  f.gn = ws.directions.data(), f.d = f.gn + nf, f.rho = f.d + nf * nr, f.scratch = f.rho + nf;
  f.beta = f.scratch + nf, f.beta_tmp = f.beta + nf, f.area = f.beta_tmp + nf, f.contact = f.area + nf;
  f.rows = nr > 1 ? f.contact + nf : f.gn;
  f.gram = ws.dense.data(), f.share = f.gram + nr * nr, f.lambda = f.share + nr, f.deficit = f.lambda + nr;
  f.centres = f.deficit + nr, f.pair_beta = f.centres + 3 * nr, f.planes = f.pair_beta + pairs;
  return f;
}

// The constraints' gradients along the normals, one row per region: the
// region's cone volume about its centre (f.centres) differentiated at each
// free corner of its triangles, 6 dV_r/dx_i . n_i.
void cone_rows(const CorrectorPart& part, const double* welded, const double* n, SmoothFrame& f) {
  const JointRegions& rs = part.regions;
  const size_t nf = part.smooth->free().size(), nr = rs.regions.size();
  std::fill(f.rows, f.rows + nf * nr, 0.0);
  for (size_t r = 0; r < nr; ++r) {
    const JointRegion& region = rs.regions[r];
    const double* c = f.centres + r * 3;
    double* row = f.rows + r * nf;
    for (uint32_t t = region.first_triangle; t < region.first_triangle + region.triangle_count; ++t)
      for (int k = 0; k < 3; ++k) {
        const uint32_t fi = part.region_corner_free[size_t(t) * 3 + size_t(k)];
        if (fi == UINT32_MAX) continue;
        const double* p = welded + size_t(rs.triangles[size_t(t) * 3 + size_t((k + 1) % 3)]) * 3;
        const double* q = welded + size_t(rs.triangles[size_t(t) * 3 + size_t((k + 2) % 3)]) * 3;
        const double a[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]}, b[3] = {q[0] - c[0], q[1] - c[1], q[2] - c[2]};
        const double* nv = n + size_t(part.smooth->free()[fi]) * 3;
        row[fi] += rs.corner_share[t] * (nv[0] * (a[1] * b[2] - a[2] * b[1]) + nv[1] * (a[2] * b[0] - a[0] * b[2]) +
                                         nv[2] * (a[0] * b[1] - a[1] * b[0]));
      }
  }
}

// Each constraint's direction d_r = K^-1 (beta c_r), c_r its row (one region:
// the part's gradient along the normals), and the small system
// sum_s (c_r . d_s) lambda_s = share_r for the multipliers; rho = sum lambda_s d_s.
void combine_regions(const CorrectorPart& part, SmoothFrame& f, uint32_t* order) {
  const size_t nf = part.smooth->free().size(), nr = part.regions.regions.size();
  for (size_t r = 0; r < nr; ++r) {
    double* dr = f.d + r * nf;
    const double* row = f.rows + r * nf;
    for (size_t i = 0; i < nf; ++i) dr[i] = f.beta[i] * row[i];
    part.smooth->solve(dr, f.scratch);
  }
  for (size_t r = 0; r < nr; ++r)
    for (size_t s = 0; s < nr; ++s) {
      const double* row = f.rows + r * nf;
      const double* ds = f.d + s * nf;
      double v = 0;
      for (size_t i = 0; i < nf; ++i) v += row[i] * ds[i];
      f.gram[r * nr + s] = v;
    }
  // A ridge on the regions' system: a region with little freedom of its own
  // (few free vertices, all near its border) gets less than its share instead
  // of a large multiplier; the exact step then makes up the part's total.
  if (nr > 1) {
    double largest = 0;
    for (size_t r = 0; r < nr; ++r) largest = std::max(largest, std::abs(f.gram[r * nr + r]));
    for (size_t r = 0; r < nr; ++r) f.gram[r * nr + r] += kRidge * largest;
  }
  solve_dense(f.gram, f.share, nr, f.lambda, order);
  for (size_t i = 0; i < nf; ++i) {
    double v = 0;
    for (size_t r = 0; r < nr; ++r) v += f.lambda[r] * f.d[r * nf + i];
    f.rho[i] = v;
  }
}

// rho for the part's one constraint: K^-1 (beta gn), scaled to the deficit.
void single_direction(const CorrectorPart& part, SmoothFrame& f, double total6) {
  const size_t nf = part.smooth->free().size();
  for (size_t i = 0; i < nf; ++i) f.d[i] = f.beta[i] * f.gn[i];
  part.smooth->solve(f.d, f.scratch);
  double dot = 0;
  for (size_t i = 0; i < nf; ++i) dot += f.gn[i] * f.d[i];
  const double lambda = dot != 0 ? total6 / dot : 0;
  for (size_t i = 0; i < nf; ++i) f.rho[i] = lambda * f.d[i];
}

// The exact step along dir: the cubic V(x + s dir) = target, again from there
// while the rounding leaves more than 1e-15 (three steps at most). False when
// it did not get there (the cubic has no root near the direction's scale).
bool exact_step(const CorrectorPart& part, double fixed6, double target, const double* origin, const double* dir,
                double* welded) {
  double s = 1, residual = 0;
  for (int pass = 0; pass < 4; ++pass) {
    if (pass > 0) {  // the check first: the volume alone is an eighth of the cubic's work
      residual = std::abs(volume6_about(part.active_tris.data(), part.active_tris.size() / 3, welded, origin) + fixed6 -
                          6 * target);
      if (residual <= 6e-15 * std::abs(target) || pass == 3) break;
    }
    double c[4];
    volume6_polynomial(part, welded, origin, dir, c);
    c[0] += fixed6;
    residual = std::abs(c[0] - 6 * target);
    s = cubic_step(c, 6 * target, pass == 0 ? s : 0.0);
    for (uint32_t w : part.smooth->free())
      for (int a = 0; a < 3; ++a) welded[w * 3 + uint32_t(a)] += s * dir[w * 3 + uint32_t(a)];
  }
  return residual <= 6e-12 * std::abs(target);
}

// dir = rho n on the free vertices (zero elsewhere on the touched ones), the
// exact step along it, and the fold check: true when the step stands; else
// the free vertices are put back.
bool step_along(const CorrectorPart& part, const SmoothFrame& f, const double* n, double fixed6, double target,
                const double* origin, double* dir, double* welded, const double* saved) {
  const std::vector<uint32_t>& free = part.smooth->free();
  for (uint32_t w : part.touched) dir[w * 3] = dir[w * 3 + 1] = dir[w * 3 + 2] = 0;
  bool any = false;
  for (size_t i = 0; i < free.size(); ++i) {
    const double* nv = n + size_t(free[i]) * 3;
    double* dv = dir + size_t(free[i]) * 3;
    for (int a = 0; a < 3; ++a) dv[a] = f.rho[i] * nv[a];
    any |= f.rho[i] != 0;
  }
  if (!any) return false;
  if (exact_step(part, fixed6, target, origin, dir, welded) && !turned_over(part, welded, saved)) return true;
  restore_base(part, welded, saved);
  return false;
}

// The largest x in [0, 1] (to 1/1024, by bisection) for which step(x) stands
// (step puts the free vertices back itself when it does not), the free
// vertices left where step(x) put them; 0 and nothing moved when none of the
// tries stood. Continuous in the pose where the fold count changes, so the
// correction does not jump between frames.
template <class Step>
double largest_standing(const CorrectorPart& part, double* welded, const double* saved, Step&& step) {
  double lo = 0, hi = 1;
  for (int it = 0; it < kShareBisections; ++it) {
    const double mid = (lo + hi) / 2;
    if (step(mid)) {
      lo = mid;
      restore_base(part, welded, saved);
    } else {
      hi = mid;
    }
  }
  return lo > 0 && step(lo) ? lo : 0;
}

// The largest share of the deficit (target - current) the band's direction
// (kept in f.scratch, scaled to the whole deficit) takes without folding, and
// the step to it (none when even a small share folds).
void band_share(const CorrectorPart& part, SmoothFrame& f, const double* n, double fixed6, double current,
                double target, const double* origin, double* dir, double* welded, const double* saved) {
  const size_t nf = part.smooth->free().size();
  const double* whole = f.scratch;
  largest_standing(part, welded, saved, [&](double share) {
    for (size_t i = 0; i < nf; ++i) f.rho[i] = share * whole[i];
    return step_along(part, f, n, fixed6, current + share * (target - current), origin, dir, welded, saved);
  });
}

// The regions' direction (`regional`) folds and the part's one (f.scratch)
// does not: the largest blend alpha regional + (1 - alpha) single that does
// not fold, and the step along it (fixed blends 0.75, 0.5, ... jumped).
void largest_blend(const CorrectorPart& part, SmoothFrame& f, const double* n, double fixed6, double target,
                   const double* origin, double* dir, double* welded, const double* saved, const double* regional) {
  const size_t nf = part.smooth->free().size();
  const double* single = f.scratch;
  auto blend = [&](double alpha) {
    for (size_t i = 0; i < nf; ++i) f.rho[i] = alpha * regional[i] + (1 - alpha) * single[i];
    return step_along(part, f, n, fixed6, target, origin, dir, welded, saved);
  };
  if (largest_standing(part, welded, saved, blend) == 0) blend(0);  // the single direction stood on its own
}

// The frame's volume gradient along the normals (f.gn) and each free vertex's
// share of the direction (f.beta): the bend factor (or 1), times (its 1-ring
// area now / at rest)^2 where the creases are spared, times its contact share.
void gradient_and_shares(const CorrectorPart& part, const CorrectionOptions& options, const Pose& pose,
                         const double* welded, const double* n, const double* g, SmoothFrame& f) {
  const std::vector<uint32_t>& free = part.smooth->free();
  const size_t nf = free.size();
  for (size_t i = 0; i < nf; ++i) {
    const double* gv = g + size_t(free[i]) * 3;
    const double* nv = n + size_t(free[i]) * 3;
    f.gn[i] = nv[0] * gv[0] + nv[1] * gv[1] + nv[2] * gv[2];
  }
  if (options.follow_bend) bend_factors(part.bend, *part.smooth, pose, kBendSmoothing, f.beta, f.pair_beta, f.beta_tmp);
  else std::fill(f.beta, f.beta + nf, 1.0);
  if (options.spare_creases) {
    free_areas(part, welded, f.area);
    for (size_t i = 0; i < nf; ++i) {
      const double squeeze = part.free_rest_area[i] > 0 ? std::min(1.0, f.area[i] / part.free_rest_area[i]) : 1.0;
      f.beta[i] *= std::pow(squeeze, kCreaseExponent);
    }
  }
  if (options.contact != ContactMode::Off)
    for (size_t i = 0; i < nf; ++i) f.beta[i] *= f.contact[i];
}

}  // namespace

CorrectionSkip VolumeCorrector::Impl::solve_smooth(const CorrectorPart& part, double target, const Pose& pose,
                                                   double* welded, Workspace& ws) const {
  const std::vector<uint32_t>& free = part.smooth->free();
  const size_t nf = free.size(), nr = part.regions.regions.size();
  SmoothFrame f = frame_views(ws, nf, nr, part.bend.pairs.size());
  // Contact first: the shares near each joint's plane (with Plane, the crossed
  // vertices back on it, and the volume they squeezed out in the deficit).
  if (options.contact != ContactMode::Off)
    contact_shares(part.contact, *part.smooth, pose, options.contact == ContactMode::Plane, welded, f.contact, f.planes);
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

  gradient_and_shares(part, options, pose, welded, n, g, f);
  const double total6 = 6 * target - volume6;
  save_base(part, welded, ws.saved.data());
  double* dir = g;  // the gradient is no longer needed: the step's direction goes there
  if (nr > 1) {
    // Each region gets back what it lost; if that folds the surface, the
    // part's one constraint over the same band, then the whole part.
    region_deficits6(part.regions, topo, pose, welded, f.centres, f.deficit);
    share_deficit(f.deficit, nr, total6, 1e-12 * std::abs(6 * target), f.share);
    cone_rows(part, welded, n, f);
    combine_regions(part, f, ws.order.data());
    if (step_along(part, f, n, fixed6, target, origin, dir, welded, ws.saved.data())) return CorrectionSkip::None;
  }
  // The part's one constraint over the same band; with regions, blended with
  // theirs as far as it does not fold, so that the shape changes gradually.
  double* regional = f.beta_tmp;  // free after the bend factors
  if (nr > 1) std::copy(f.rho, f.rho + nf, regional);
  single_direction(part, f, total6);
  if (std::all_of(f.rho, f.rho + nf, [](double r) { return r == 0; })) return CorrectionSkip::NoFreedom;
  double* single = f.scratch;
  std::copy(f.rho, f.rho + nf, single);
  if (step_along(part, f, n, fixed6, target, origin, dir, welded, ws.saved.data())) {
    if (nr == 1) return CorrectionSkip::None;
    restore_base(part, welded, ws.saved.data());
    largest_blend(part, f, n, fixed6, target, origin, dir, welded, ws.saved.data(), regional);
    return CorrectionSkip::None;
  }
  // Too much volume for the joint band to take without folding: the band
  // takes what it can, the whole part the rest (uniform weighting along the
  // normals), so the shape changes gradually when a frame crosses the limit.
  band_share(part, f, n, fixed6, volume6 / 6, target, origin, dir, welded, ws.saved.data());
  const CorrectionSkip wide = solve_normal(*part.wide, target, pose, welded, ws, uniform);
  return wide == CorrectionSkip::None ? CorrectionSkip::Widened : wide;
}

}  // namespace volskin
