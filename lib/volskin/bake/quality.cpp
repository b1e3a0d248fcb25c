#include "bake/quality.h"

#include <algorithm>
#include <cmath>

#include "mesh/normals.h"
#include "mesh/self_intersections.h"
#include "rig/skinner.h"
#include "volskin/math.h"

namespace volskin {
namespace {

constexpr double kBentRadians = 5.0 * M_PI / 180.0;
constexpr double kJointRegion = 0.9;

// Unit quaternion (x, y, z, w) of a rotation matrix (column-major 3x3).
void matrix_to_quaternion(const double* r, double* q) {
  const double m00 = r[0], m11 = r[4], m22 = r[8];
  const double trace = m00 + m11 + m22;
  if (trace > 0) {
    const double s = 2 * std::sqrt(trace + 1);
    q[3] = 0.25 * s, q[0] = (r[5] - r[7]) / s, q[1] = (r[6] - r[2]) / s, q[2] = (r[1] - r[3]) / s;
  } else if (m00 > m11 && m00 > m22) {
    const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
    q[3] = (r[5] - r[7]) / s, q[0] = 0.25 * s, q[1] = (r[3] + r[1]) / s, q[2] = (r[6] + r[2]) / s;
  } else if (m11 > m22) {
    const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
    q[3] = (r[6] - r[2]) / s, q[0] = (r[3] + r[1]) / s, q[1] = 0.25 * s, q[2] = (r[7] + r[5]) / s;
  } else {
    const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
    q[3] = (r[1] - r[3]) / s, q[0] = (r[6] + r[2]) / s, q[1] = (r[7] + r[5]) / s, q[2] = 0.25 * s;
  }
}

Vec3 rotate(const double* q, Vec3 v) {
  const Vec3 qv{q[0], q[1], q[2]};
  const Vec3 t = 2.0 * cross(qv, v);
  return v + q[3] * t + cross(qv, t);
}

double length(Vec3 v) { return std::sqrt(dot(v, v)); }

Vec3 at(const double* p, uint32_t i) { return {p[i * 3], p[i * 3 + 1], p[i * 3 + 2]}; }

Vec3 face_normal(const double* p, const uint32_t* t) {
  const Vec3 a = at(p, t[0]);
  return cross(at(p, t[1]) - a, at(p, t[2]) - a);
}

// The real (not capped) triangles of every component, in component order.
template <class F>
void for_each_real_triangle(const Topology& topo, F&& f) {
  for (const Component& c : topo.components)
    for (uint32_t t = 0; t + c.cap_triangles < c.triangle_count; ++t)
      f(topo.component_triangles.data() + (size_t(c.first_triangle) + t) * 3);
}

}  // namespace

QualityMeter::QualityMeter(const Character& ch, const Topology& topo) : ch_(ch), topo_(topo), misplaced_(ch, topo) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < ch.rest_positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], ch.rest_positions[i]);
    hi[i % 3] = std::max(hi[i % 3], ch.rest_positions[i]);
  }
  if (!ch.rest_positions.empty()) diagonal_ = length(Vec3{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const uint32_t nw = topo.welded_count();
  const size_t width = size_t(ch.influences_per_vertex);
  joint_region_.resize(nw);
  main_joints_.resize(size_t(nw) * 2);
  for (uint32_t w = 0; w < nw; ++w) {
    const size_t v = topo.representative[w];
    const double* wv = ch.influence_weights.data() + v * width;
    size_t first = 0, second = width;
    for (size_t k = 1; k < width; ++k)
      if (wv[k] > wv[first]) first = k;
    for (size_t k = 0; k < width; ++k)
      if (k != first && (second == width || wv[k] > wv[second])) second = k;
    if (second == width || !(wv[second] > 0)) second = first;
    joint_region_[w] = ch.influence_weights[v * width + first] < kJointRegion;
    main_joints_[w * 2] = ch.influence_joints[v * width + first];
    main_joints_[w * 2 + 1] = ch.influence_joints[v * width + second];
  }
  // Neighbours over real triangles (caps are virtual), each edge once per side.
  std::vector<std::vector<uint32_t>> nb(nw);
  for_each_real_triangle(topo, [&](const uint32_t* t) {
    for (int e = 0; e < 3; ++e) {
      nb[t[e]].push_back(t[(e + 1) % 3]);
      nb[t[(e + 1) % 3]].push_back(t[e]);
    }
    const Vec3 n = face_normal(topo.welded_rest.data(), t);
    const double l = length(n);
    const Vec3 unit = l > 0 ? (1 / l) * n : Vec3{0, 0, 0};
    rest_normals_.insert(rest_normals_.end(), {unit.x, unit.y, unit.z});
    real_triangles_.insert(real_triangles_.end(), t, t + 3);
  });
  rest_self_intersections_ =
      count_self_intersections(real_triangles_.data(), real_triangles_.size() / 3, topo.welded_rest.data());
  adjacency_start_.push_back(0);
  for (auto& list : nb) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    adjacency_.insert(adjacency_.end(), list.begin(), list.end());
    adjacency_start_.push_back(uint32_t(adjacency_.size()));
  }
}

QualityMeter::Workspace QualityMeter::make_workspace() const {
  Workspace ws;
  const size_t n = size_t(topo_.welded_count()) * 3;
  ws.u.assign(n, 0.0), ws.lbs.resize(n), ws.final_.resize(n), ws.base.resize(n), ws.normals.resize(n);
  ws.centres.resize(misplaced_.centre_count());
  ws.rotations.resize(size_t(ch_.joint_count) * 4);
  ws.scratch.resize(size_t(topo_.welded_count()) * 4);
  return ws;
}

void QualityMeter::joint_rotations(const Pose& pose, double* quats) const {
  for (int j = 0; j < ch_.joint_count; ++j) {
    const double* m = pose.joint_matrices.data() + size_t(j) * 12;
    double r[9], s[9];
    polar_decomposition(m, r, s);
    matrix_to_quaternion(r, quats + size_t(j) * 4);
  }
}

// Per welded vertex its blended rotation (in ws.scratch, 4 each), then per
// triangle the normalised sum of its corners' as the expected turn of its rest normal.
void QualityMeter::count_inversions(const Workspace& ws, QualityRow& row) const {
  size_t count = 0, fresh = 0, fresh_base = 0, t = 0;
  for_each_real_triangle(topo_, [&](const uint32_t* tri) {
    double q[4] = {0, 0, 0, 0};
    const double* q0 = ws.scratch.data() + size_t(tri[0]) * 4;
    for (int k = 0; k < 3; ++k) {
      const double* qk = ws.scratch.data() + size_t(tri[k]) * 4;
      const double sign = q0[0] * qk[0] + q0[1] * qk[1] + q0[2] * qk[2] + q0[3] * qk[3] < 0 ? -1 : 1;
      for (int i = 0; i < 4; ++i) q[i] += sign * qk[i];
    }
    const double ql = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double* n0 = rest_normals_.data() + t * 3;
    ++t;
    if (!(ql > 0)) return;
    for (double& x : q) x /= ql;
    const Vec3 expected = rotate(q, Vec3{n0[0], n0[1], n0[2]});
    const bool plain = dot(face_normal(ws.lbs.data(), tri), expected) < 0;
    const bool moved = dot(face_normal(ws.final_.data(), tri), expected) < 0;
    const bool base = dot(face_normal(ws.base.data(), tri), expected) < 0;
    count += moved;
    fresh += moved && !plain;
    fresh_base += moved && !base;
  });
  row.inversions = double(count);
  row.new_inversions = double(fresh);
  row.new_inversions_base = double(fresh_base);
}

void QualityMeter::displacement(const double* lbs, const double* final_positions, Workspace& ws) const {
  gather_welded(topo_, lbs, ws.lbs.data());
  gather_welded(topo_, final_positions, ws.final_.data());
  for (size_t i = 0; i < ws.u.size(); ++i) ws.u[i] = ws.final_[i] - ws.lbs[i];
}

void QualityMeter::measure(const Pose& pose, const double* lbs, const double* base, const double* final_positions,
                           const std::vector<double>* previous_u, Workspace& ws, QualityRow& row) const {
  const uint32_t nw = topo_.welded_count();
  displacement(lbs, final_positions, ws);
  gather_welded(topo_, base ? base : lbs, ws.base.data());
  row.misplaced = misplaced_.measure(pose, ws.lbs.data(), ws.final_.data(), ws.centres.data());
  const size_t crossing = count_self_intersections(real_triangles_.data(), real_triangles_.size() / 3, ws.final_.data());
  row.self_intersections = double(crossing) - double(rest_self_intersections_);
  std::fill(ws.normals.begin(), ws.normals.end(), 0.0);
  for_each_real_triangle(topo_, [&](const uint32_t* t) { add_face_normals(t, 1, ws.lbs.data(), nullptr, ws.normals.data()); });

  // Blended rotation per welded vertex, with the main joint's hemisphere.
  joint_rotations(pose, ws.rotations.data());
  const size_t width = size_t(ch_.influences_per_vertex);
  double total = 0, share = 0, idle = 0, tangential = 0, lu2 = 0, u2 = 0, max_u = 0, pop = 0;
  for (uint32_t w = 0; w < nw; ++w) {
    const size_t v = topo_.representative[w];
    const double* qm = ws.rotations.data() + size_t(main_joints_[w * 2]) * 4;
    double* qv = ws.scratch.data() + size_t(w) * 4;
    std::fill(qv, qv + 4, 0.0);
    for (size_t k = 0; k < width; ++k) {
      const double x = ch_.influence_weights[v * width + k];
      const double* qj = ws.rotations.data() + size_t(ch_.influence_joints[v * width + k]) * 4;
      const double sign = qm[0] * qj[0] + qm[1] * qj[1] + qm[2] * qj[2] + qm[3] * qj[3] < 0 ? -x : x;
      for (int i = 0; i < 4; ++i) qv[i] += sign * qj[i];
    }
    const Vec3 u = at(ws.u.data(), w);
    const double ul = length(u);
    total += ul;
    max_u = std::max(max_u, ul);
    if (joint_region_[w]) share += ul;
    const double* qa = ws.rotations.data() + size_t(main_joints_[w * 2]) * 4;
    const double* qb = ws.rotations.data() + size_t(main_joints_[w * 2 + 1]) * 4;
    const double c = std::min(1.0, std::abs(qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3]));
    if (2 * std::acos(c) < kBentRadians) idle += ul;
    Vec3 n = at(ws.normals.data(), w);
    const double nl = length(n);
    if (nl > 0) n = (1 / nl) * n;
    tangential += length(u - dot(u, n) * n);
    const uint32_t a = adjacency_start_[w], b = adjacency_start_[w + 1];
    if (b > a) {
      Vec3 mean{0, 0, 0};
      for (uint32_t k = a; k < b; ++k) mean = mean + at(ws.u.data(), adjacency_[k]);
      const Vec3 lu = u - (1.0 / double(b - a)) * mean;
      lu2 += dot(lu, lu);
      u2 += dot(u, u);
    }
    if (previous_u) pop = std::max(pop, length(u - at(previous_u->data(), w)));
  }
  row.share = total > 0 ? share / total : NAN;
  row.idle = total > 0 ? idle / total : NAN;
  row.tangential = total > 0 ? tangential / total : NAN;
  row.roughness = u2 > 0 ? std::sqrt(lu2 / u2) : NAN;
  row.max_displacement_ratio = diagonal_ > 0 ? max_u / diagonal_ : 0;
  row.pop = diagonal_ > 0 ? pop / diagonal_ : 0;
  count_inversions(ws, row);
}

}  // namespace volskin
