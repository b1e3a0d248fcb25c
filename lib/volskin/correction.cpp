#include "volskin/correction.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "volskin/volume.h"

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

double joint_gamma(double w_max, double p, double q) {
  const double base = 1 - std::pow(std::min(1.0, std::max(0.0, w_max)), q);
  return base <= 0 ? 0.0 : std::pow(base, p);
}

VolumeCorrector::VolumeCorrector(const Character& ch, const Topology& topo, const CorrectionOptions& options)
    : ch_(ch), topo_(topo), options_(options) {
  const uint32_t nw = topo.welded_count();
  const size_t width = size_t(ch.influences_per_vertex);
  gamma_.assign(nw, 1.0);
  // The single joint a welded vertex is wholly bound to, or -1.
  std::vector<int64_t> sole_joint(nw, -1);
  for (uint32_t w = 0; w < nw; ++w) {
    const uint32_t v = topo.representative[w];
    double wmax = 0;
    for (size_t k = 0; k < width; ++k) wmax = std::max(wmax, ch.influence_weights[v * width + k]);
    if (options.weighting == Weighting::Joint) gamma_[w] = joint_gamma(wmax, options.p, options.q);
    if (wmax == 1.0)
      for (size_t k = 0; k < width; ++k)
        if (ch.influence_weights[v * width + k] == 1.0) sole_joint[w] = ch.influence_joints[v * width + k];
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

  parts_.resize(topo.components.size());
  for (uint32_t ci : topo.closed_components) {
    const Component& c = topo.components[ci];
    double total = 0;
    for (uint32_t k = 0; k < c.vertex_count; ++k) total += gamma_[topo.component_vertices[c.first_vertex + k]];
    if (!(total > 0)) {
      for (uint32_t k = 0; k < c.vertex_count; ++k) gamma_[topo.component_vertices[c.first_vertex + k]] = 1.0;
      warnings_.push_back("component " + c.label +
                          ": joint weighting gives gamma = 0 on every vertex (all rigidly bound); using uniform weighting");
    }
    Part& part = parts_[ci];
    part.instance = c.instance;
    const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
    part.origin_vertex = tris[0];
    for (int a = 0; a < 3; ++a) part.origin_rest[a] = topo.welded_rest[size_t(tris[0]) * 3 + size_t(a)];
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      const uint32_t w = topo.component_vertices[c.first_vertex + k];
      if (gamma_[w] > 0) part.active.push_back(w);
    }
    std::vector<char> touched(nw, 0);
    std::map<uint32_t, std::vector<uint32_t>> by_joint;
    for (uint32_t t = 0; t < c.triangle_count; ++t) {
      const uint32_t* tri = tris + size_t(t) * 3;
      if (gamma_[tri[0]] > 0 || gamma_[tri[1]] > 0 || gamma_[tri[2]] > 0) {
        part.active_tris.insert(part.active_tris.end(), tri, tri + 3);
        for (int k = 0; k < 3; ++k) touched[tri[k]] = 1;
      } else if (sole_joint[tri[0]] >= 0 && sole_joint[tri[0]] == sole_joint[tri[1]] && sole_joint[tri[0]] == sole_joint[tri[2]]) {
        auto& list = by_joint[uint32_t(sole_joint[tri[0]])];
        list.insert(list.end(), tri, tri + 3);
      } else {
        part.fixed_tris.insert(part.fixed_tris.end(), tri, tri + 3);
      }
    }
    for (uint32_t k = 0; k < c.vertex_count; ++k) {
      const uint32_t w = topo.component_vertices[c.first_vertex + k];
      if (touched[w]) part.touched.push_back(w);
    }
    // Closed-form terms: for triangles moved by one affine map A p + t,
    // det[A p1 + tau, A p2 + tau, A p3 + tau] = det(A) det[p1, p2, p3] + tau . cof(A) (p1 x p2 + p2 x p3 + p3 x p1).
    for (const auto& [joint, list] : by_joint) {
      RigidGroup g{joint, 0, {0, 0, 0}};
      for (size_t t = 0; t < list.size(); t += 3) {
        Vec3 p[3];
        for (int k = 0; k < 3; ++k) {
          const double* r = topo.welded_rest.data() + size_t(list[t + size_t(k)]) * 3;
          p[k] = {r[0] - part.origin_rest[0], r[1] - part.origin_rest[1], r[2] - part.origin_rest[2]};
        }
        g.s0 += dot(p[0], cross(p[1], p[2]));
        const Vec3 n = cross(p[0], p[1]) + cross(p[1], p[2]) + cross(p[2], p[0]);
        g.n[0] += n.x, g.n[1] += n.y, g.n[2] += n.z;
      }
      part.rigid.push_back(g);
      part.rigid_tris.insert(part.rigid_tris.end(), list.begin(), list.end());
    }
  }
}

VolumeCorrector::Workspace VolumeCorrector::make_workspace() const {
  Workspace ws;
  ws.gradient.assign(size_t(topo_.welded_count()) * 3, 0.0);
  ws.normal.assign(size_t(topo_.welded_count()) * 3, 0.0);
  return ws;
}

CorrectionSkip VolumeCorrector::admissible(double current, double target) const {
  const double dv = target - current;
  if (std::abs(dv) <= 1e-14 * std::abs(target)) return CorrectionSkip::AtTarget;  // rounding level
  if (target != 0 && (current > 0) != (target > 0)) return CorrectionSkip::SignFlip;
  if (std::abs(dv) > options_.max_change * std::abs(target)) return CorrectionSkip::TooLarge;
  return CorrectionSkip::None;
}

double VolumeCorrector::fixed_volume6(const Part& part, const Pose& pose, const double* welded, const double* o) const {
  double v = volume6_about(part.fixed_tris.data(), part.fixed_tris.size() / 3, welded, o);
  const Instance& inst = ch_.instances[size_t(part.instance)];
  const double* mw = pose.morph_weights.data() + pose.morph_offset[size_t(part.instance)];
  bool morphed = false;
  for (int t = 0; t < inst.morph_target_count; ++t) morphed |= mw[t] != 0;
  if (morphed)  // the closed form assumes the rest positions; morphs move them
    return v + volume6_about(part.rigid_tris.data(), part.rigid_tris.size() / 3, welded, o);
  for (const RigidGroup& g : part.rigid) {
    const double* m = pose.joint_matrices.data() + size_t(g.joint) * 12;
    const Vec3 a{m[0], m[1], m[2]}, b{m[3], m[4], m[5]}, c{m[6], m[7], m[8]};
    const Vec3 tau{m[0] * part.origin_rest[0] + m[3] * part.origin_rest[1] + m[6] * part.origin_rest[2] + m[9] - o[0],
                   m[1] * part.origin_rest[0] + m[4] * part.origin_rest[1] + m[7] * part.origin_rest[2] + m[10] - o[1],
                   m[2] * part.origin_rest[0] + m[5] * part.origin_rest[1] + m[8] * part.origin_rest[2] + m[11] - o[2]};
    const Vec3 cof_n = g.n[0] * cross(b, c) + g.n[1] * cross(c, a) + g.n[2] * cross(a, b);
    v += det3(m) * g.s0 + dot(tau, cof_n);
  }
  return v;
}

CorrectionSkip VolumeCorrector::correct(size_t ci, double target, const Pose& pose, double* welded, Workspace& ws) const {
  const Part& part = parts_[ci];
  switch (options_.method) {
    case CorrectionMethod::Axis: return correct_axis(part, target, pose, welded, ws);
    case CorrectionMethod::Normal: return correct_normal(part, target, pose, welded, ws);
    default: return CorrectionSkip::None;
  }
}

CorrectionSkip VolumeCorrector::correct_axis(const Part& part, double target, const Pose& pose, double* welded,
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
    for (uint32_t w : part.active) norm += gamma_[w] * g[w] * g[w];
    if (!(norm > 0)) continue;
    // V is linear in this axis (gradient g / 6), so u = lambda gamma g meets
    // the share exactly: dV/3, then half of what is left, then all of it, so
    // the rounding of earlier passes is absorbed.
    const double lambda = (target6 - volume6) / double(pass < 3 ? 3 - axis : 1) / norm;
    for (uint32_t w : part.active) welded[w * 3 + uint32_t(axis)] += lambda * gamma_[w] * g[w];
    moved = true;
  }
  return moved ? CorrectionSkip::None : CorrectionSkip::NoFreedom;
}

CorrectionSkip VolumeCorrector::correct_normal(const Part& part, double target, const Pose& pose, double* welded,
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
  for (size_t t = 0; t < count; ++t) {
    const double* a = welded + size_t(tris[t * 3]) * 3;
    const double* b = welded + size_t(tris[t * 3 + 1]) * 3;
    const double* d = welded + size_t(tris[t * 3 + 2]) * 3;
    const Vec3 fn = cross(Vec3{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, Vec3{d[0] - a[0], d[1] - a[1], d[2] - a[2]});
    for (int e = 0; e < 3; ++e) {
      double* nv = n + size_t(tris[t * 3 + uint32_t(e)]) * 3;
      nv[0] += fn.x, nv[1] += fn.y, nv[2] += fn.z;
    }
  }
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
      volume6 += p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) + p[0][1] * (p[1][2] * p[2][0] - p[1][0] * p[2][2]) +
                 p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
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
      norm += gamma_[w] * d * d;
    }
    if (!(norm > 0)) return CorrectionSkip::NoFreedom;
    const double lambda = residual6 / norm;
    for (uint32_t w : part.active) {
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
