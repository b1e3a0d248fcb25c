#include "volskin/correction.h"

#include <algorithm>
#include <cmath>

#include "volskin/volume.h"

namespace volskin {

double joint_gamma(double w_max, double p, double q) {
  const double base = 1 - std::pow(std::min(1.0, std::max(0.0, w_max)), q);
  return base <= 0 ? 0.0 : std::pow(base, p);
}

void axis_gradient(const uint32_t* tris, size_t count, const double* pos, const double* o, int axis, double* g) {
  // Cyclic coordinates: for axis x, (a, b, c) = (x, y, z); for y, (y, z, x); for z, (z, x, y).
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  for (size_t t = 0; t < count; ++t) {
    const uint32_t i = tris[t * 3], j = tris[t * 3 + 1], k = tris[t * 3 + 2];
    const double bi = pos[i * 3 + uint32_t(b)] - o[b], ci = pos[i * 3 + uint32_t(c)] - o[c];
    const double bj = pos[j * 3 + uint32_t(b)] - o[b], cj = pos[j * 3 + uint32_t(c)] - o[c];
    const double bk = pos[k * 3 + uint32_t(b)] - o[b], ck = pos[k * 3 + uint32_t(c)] - o[c];
    g[i] += (bj * ck - cj * bk) / 6;
    g[j] += (bk * ci - ck * bi) / 6;
    g[k] += (bi * cj - ci * bj) / 6;
  }
}

VolumeCorrector::VolumeCorrector(const Character& ch, const Topology& topo, const CorrectionOptions& options)
    : topo_(topo), options_(options) {
  const uint32_t nw = topo.welded_count();
  gamma_.assign(nw, 1.0);
  if (options.weighting == Weighting::Joint) {
    const size_t width = size_t(ch.influences_per_vertex);
    for (uint32_t w = 0; w < nw; ++w) {
      const uint32_t v = topo.representative[w];
      double wmax = 0;
      for (size_t k = 0; k < width; ++k) wmax = std::max(wmax, ch.influence_weights[v * width + k]);
      gamma_[w] = joint_gamma(wmax, options.p, options.q);
    }
  }
  if (options.smooth_iterations > 0) {
    // Jacobi iterations of the umbrella Laplacian on the welded rest mesh:
    // gamma <- (gamma + mean of neighbours) / 2. Spreads the correction smoothly
    // around joints instead of ending in a step where w_max reaches 1.
    std::vector<double> next(nw), sum(nw);
    std::vector<uint32_t> degree(nw);
    for (int it = 0; it < options.smooth_iterations; ++it) {
      std::fill(sum.begin(), sum.end(), 0.0);
      std::fill(degree.begin(), degree.end(), 0u);
      const auto& t = topo.component_triangles;
      for (size_t i = 0; i + 2 < t.size(); i += 3)
        for (int e = 0; e < 3; ++e) {
          const uint32_t a = t[i + size_t(e)], b = t[i + size_t((e + 1) % 3)];
          sum[a] += gamma_[b], ++degree[a];
          sum[b] += gamma_[a], ++degree[b];
        }
      for (uint32_t w = 0; w < nw; ++w) next[w] = degree[w] ? 0.5 * (gamma_[w] + sum[w] / degree[w]) : gamma_[w];
      gamma_.swap(next);
    }
  }
  for (uint32_t ci : topo.closed_components) {
    const Component& c = topo.components[ci];
    double total = 0;
    for (uint32_t k = 0; k < c.vertex_count; ++k) total += gamma_[topo.component_vertices[c.first_vertex + k]];
    if (total > 0) continue;
    for (uint32_t k = 0; k < c.vertex_count; ++k) gamma_[topo.component_vertices[c.first_vertex + k]] = 1.0;
    warnings_.push_back("component " + c.label +
                        ": joint weighting gives gamma = 0 on every vertex (all rigidly bound); using uniform weighting");
  }
}

VolumeCorrector::Workspace VolumeCorrector::make_workspace() const {
  Workspace ws;
  ws.gradient.assign(size_t(topo_.welded_count()) * 3, 0.0);
  ws.normal.assign(size_t(topo_.welded_count()) * 3, 0.0);
  return ws;
}

CorrectionSkip VolumeCorrector::correct(size_t ci, double target, double* welded, Workspace& ws) const {
  const Component& c = topo_.components[ci];
  const uint32_t* tris = topo_.component_triangles.data() + size_t(c.first_triangle) * 3;
  const double current = signed_volume(tris, c.triangle_count, welded);
  const double dv = target - current;
  if (std::abs(dv) <= 1e-15 * std::abs(target)) return CorrectionSkip::AtTarget;
  if (target != 0 && (current > 0) != (target > 0)) return CorrectionSkip::SignFlip;
  if (std::abs(dv) > options_.max_change * std::abs(target)) return CorrectionSkip::TooLarge;
  switch (options_.method) {
    case CorrectionMethod::Axis: return correct_axis(c, target, welded, ws);
    case CorrectionMethod::Normal: return correct_normal(c, target, welded, ws);
    default: return CorrectionSkip::None;
  }
}

CorrectionSkip VolumeCorrector::correct_axis(const Component& c, double target, double* welded, Workspace& ws) const {
  const uint32_t* tris = topo_.component_triangles.data() + size_t(c.first_triangle) * 3;
  const uint32_t* verts = topo_.component_vertices.data() + c.first_vertex;
  const double* o0 = welded + size_t(tris[0]) * 3;
  const double origin[3] = {o0[0], o0[1], o0[2]};  // copied: the vertex itself may move
  double* g = ws.gradient.data();
  for (int axis = 0; axis < 3; ++axis) {
    for (uint32_t k = 0; k < c.vertex_count; ++k) g[verts[k]] = 0;
    axis_gradient(tris, c.triangle_count, welded, origin, axis, g);
    // V is linear in this axis: V = <g, x - o>, exactly.
    double volume = 0, norm = 0;
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      const uint32_t w = verts[k];
      volume += g[w] * (welded[w * 3 + uint32_t(axis)] - origin[axis]);
      norm += gamma_[w] * g[w] * g[w];
    }
    if (!(norm > 0)) return CorrectionSkip::NoFreedom;
    // The remaining residual split over the remaining axes: dV/3, then half of
    // what is left, then all of it, so rounding of earlier passes is absorbed.
    const double lambda = (target - volume) / double(3 - axis) / norm;
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      const uint32_t w = verts[k];
      welded[w * 3 + uint32_t(axis)] += lambda * gamma_[w] * g[w];
    }
  }
  return CorrectionSkip::None;
}

CorrectionSkip VolumeCorrector::correct_normal(const Component& c, double target, double* welded, Workspace& ws) const {
  const uint32_t* tris = topo_.component_triangles.data() + size_t(c.first_triangle) * 3;
  const uint32_t* verts = topo_.component_vertices.data() + c.first_vertex;
  const double* o0 = welded + size_t(tris[0]) * 3;
  const double origin[3] = {o0[0], o0[1], o0[2]};
  double* n = ws.normal.data();
  double* g = ws.gradient.data();

  // Unit vertex normals of the skinned frame: area-weighted face normals.
  for (uint32_t k = 0; k < c.vertex_count; ++k) n[verts[k] * 3] = n[verts[k] * 3 + 1] = n[verts[k] * 3 + 2] = 0;
  for (uint32_t t = 0; t < c.triangle_count; ++t) {
    const double* a = welded + size_t(tris[t * 3]) * 3;
    const double* b = welded + size_t(tris[t * 3 + 1]) * 3;
    const double* d = welded + size_t(tris[t * 3 + 2]) * 3;
    const Vec3 fn = cross(Vec3{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, Vec3{d[0] - a[0], d[1] - a[1], d[2] - a[2]});
    for (int e = 0; e < 3; ++e) {
      double* nv = n + size_t(tris[t * 3 + uint32_t(e)]) * 3;
      nv[0] += fn.x, nv[1] += fn.y, nv[2] += fn.z;
    }
  }
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    double* nv = n + size_t(verts[k]) * 3;
    const double len = std::sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
    if (len > 0) nv[0] /= len, nv[1] /= len, nv[2] /= len;
  }

  // Linearise, solve, move, and repeat with fresh gradients until the residual
  // stops shrinking (rounding level): a few iterations.
  double previous = INFINITY;
  for (int it = 0; it < 30; ++it) {
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      double* gv = g + size_t(verts[k]) * 3;
      gv[0] = gv[1] = gv[2] = 0;
    }
    // Full gradient v_i = (V^YZ_i, V^XZ_i, V^XY_i), accumulated per triangle.
    for (uint32_t t = 0; t < c.triangle_count; ++t) {
      const uint32_t idx[3] = {tris[t * 3], tris[t * 3 + 1], tris[t * 3 + 2]};
      double p[3][3];
      for (int e = 0; e < 3; ++e)
        for (int a = 0; a < 3; ++a) p[e][a] = welded[idx[e] * 3 + uint32_t(a)] - origin[a];
      for (int e = 0; e < 3; ++e) {
        const double* pj = p[(e + 1) % 3];
        const double* pk = p[(e + 2) % 3];
        double* gv = g + size_t(idx[e]) * 3;
        gv[0] += (pj[1] * pk[2] - pj[2] * pk[1]) / 6;
        gv[1] += (pj[2] * pk[0] - pj[0] * pk[2]) / 6;
        gv[2] += (pj[0] * pk[1] - pj[1] * pk[0]) / 6;
      }
    }
    double volume = 0, norm = 0;
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      const uint32_t w = verts[k];
      const double* gv = g + size_t(w) * 3;
      const double* nv = n + size_t(w) * 3;
      volume += gv[0] * (welded[w * 3] - origin[0]);  // V = <V^YZ, x>
      const double d = nv[0] * gv[0] + nv[1] * gv[1] + nv[2] * gv[2];
      norm += gamma_[w] * d * d;
    }
    const double residual = target - volume;
    if (std::abs(residual) <= 1e-15 * std::abs(target) || std::abs(residual) >= previous) break;
    previous = std::abs(residual);
    if (!(norm > 0)) return CorrectionSkip::NoFreedom;
    const double lambda = residual / norm;
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      const uint32_t w = verts[k];
      const double* gv = g + size_t(w) * 3;
      const double* nv = n + size_t(w) * 3;
      const double rho = lambda * gamma_[w] * (nv[0] * gv[0] + nv[1] * gv[1] + nv[2] * gv[2]);
      welded[w * 3] += rho * nv[0];
      welded[w * 3 + 1] += rho * nv[1];
      welded[w * 3 + 2] += rho * nv[2];
    }
  }
  return CorrectionSkip::None;
}

}  // namespace volskin
