#include <algorithm>
#include <cmath>
#include <map>

#include "correction/corrector_impl.h"
#include "mesh/volume.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

// The single joint each welded vertex is wholly bound to, or -1.
std::vector<int64_t> sole_joints(const Character& ch, const Topology& topo) {
  const size_t width = size_t(ch.influences_per_vertex);
  std::vector<int64_t> sole(topo.welded_count(), -1);
  for (uint32_t w = 0; w < topo.welded_count(); ++w) {
    const uint32_t v = topo.representative[w];
    for (size_t k = 0; k < width; ++k)
      if (ch.influence_weights[v * width + k] == 1.0) sole[w] = ch.influence_joints[v * width + k];
  }
  return sole;
}

// Closed-form terms: for triangles moved by one affine map A p + t,
// det[A p1 + tau, A p2 + tau, A p3 + tau] = det(A) det[p1, p2, p3] + tau . cof(A) (p1 x p2 + p2 x p3 + p3 x p1).
RigidGroup rigid_group(uint32_t joint, const std::vector<uint32_t>& tris, const Topology& topo, const double* o) {
  RigidGroup g{joint, 0, {0, 0, 0}};
  for (size_t t = 0; t < tris.size(); t += 3) {
    Vec3 p[3];
    for (int k = 0; k < 3; ++k) {
      const double* r = topo.welded_rest.data() + size_t(tris[t + size_t(k)]) * 3;
      p[k] = {r[0] - o[0], r[1] - o[1], r[2] - o[2]};
    }
    g.s0 += dot(p[0], cross(p[1], p[2]));
    const Vec3 n = cross(p[0], p[1]) + cross(p[1], p[2]) + cross(p[2], p[0]);
    g.n[0] += n.x, g.n[1] += n.y, g.n[2] += n.z;
  }
  return g;
}

// Sorts the component's triangles into active (a free corner), rigid (bound
// wholly to one joint: closed form) and fixed (the rest).
CorrectorPart make_part(const Component& c, const Topology& topo, const std::vector<double>& gamma,
                        const std::vector<int64_t>& sole_joint) {
  CorrectorPart part;
  part.instance = c.instance;
  const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
  part.origin_vertex = tris[0];
  for (int a = 0; a < 3; ++a) part.origin_rest[a] = topo.welded_rest[size_t(tris[0]) * 3 + size_t(a)];
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    const uint32_t w = topo.component_vertices[c.first_vertex + k];
    if (gamma[w] > 0) part.active.push_back(w);
  }
  std::vector<char> touched(topo.welded_count(), 0);
  std::map<uint32_t, std::vector<uint32_t>> by_joint;
  for (uint32_t t = 0; t < c.triangle_count; ++t) {
    const uint32_t* tri = tris + size_t(t) * 3;
    if (gamma[tri[0]] > 0 || gamma[tri[1]] > 0 || gamma[tri[2]] > 0) {
      part.active_tris.insert(part.active_tris.end(), tri, tri + 3);
      for (int k = 0; k < 3; ++k) touched[tri[k]] = 1;
    } else if (sole_joint[tri[0]] >= 0 && sole_joint[tri[0]] == sole_joint[tri[1]] &&
               sole_joint[tri[0]] == sole_joint[tri[2]]) {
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
  for (const auto& [joint, list] : by_joint) {
    part.rigid.push_back(rigid_group(joint, list, topo, part.origin_rest));
    part.rigid_tris.insert(part.rigid_tris.end(), list.begin(), list.end());
  }
  return part;
}

}  // namespace

void validate(const CorrectionOptions& co) {
  if (!(co.p > 0) || !(co.q > 0) || !std::isfinite(co.p) || !std::isfinite(co.q))
    throw OptionError("correction.p/q", "joint weighting exponents must be positive numbers");
  if (co.smooth_iterations < 0 || co.smooth_iterations > 1000)
    throw OptionError("correction.smooth_iterations", "must be between 0 and 1000 iterations");
  if (!(co.max_change > 0)) throw OptionError("correction.max_change", "must be a positive fraction");
  if (!(co.mu >= 0) || !std::isfinite(co.mu)) throw OptionError("correction.mu", "must be a number >= 0");
  if (co.normal_smoothing < 0 || co.normal_smoothing > 1000)
    throw OptionError("correction.normal_smoothing", "must be between 0 and 1000 iterations");
}

VolumeCorrector::VolumeCorrector(const Character& ch, const Topology& topo, const CorrectionOptions& options) {
  std::vector<std::string> notes;
  std::vector<double> gamma = vertex_gamma(ch, topo, options, notes);
  auto impl = std::make_unique<Impl>(Impl{ch, topo, options, std::move(gamma), {}, {}, std::move(notes)});
  const std::vector<int64_t> sole_joint = sole_joints(ch, topo);
  impl->parts.resize(topo.components.size());
  for (uint32_t ci : topo.closed_components) {
    const Component& c = topo.components[ci];
    double total = 0;
    for (uint32_t k = 0; k < c.vertex_count; ++k) total += impl->gamma[topo.component_vertices[c.first_vertex + k]];
    if (!(total > 0)) {
      for (uint32_t k = 0; k < c.vertex_count; ++k) impl->gamma[topo.component_vertices[c.first_vertex + k]] = 1.0;
      const bool painted = options.weighting == Weighting::Attribute || options.weighting == Weighting::JointTimesAttribute;
      impl->warnings.push_back("component " + c.label +
                               (painted ? ": the painted weighting (" + options.gamma_attribute +
                                              ") gives gamma = 0 on every vertex; using uniform weighting"
                                        : std::string(": joint weighting gives gamma = 0 on every vertex (all rigidly "
                                                      "bound); using uniform weighting")));
    }
    impl->parts[ci] = make_part(c, topo, impl->gamma, sole_joint);
    if (options.method == CorrectionMethod::Smooth) {
      CorrectorPart& part = impl->parts[ci];
      part.smooth = std::make_unique<SmoothSystem>(topo, c, impl->gamma, options.mu);
      part.regions = make_joint_regions(ch, topo, c, part.smooth->free(), options.constraint == VolumeConstraint::Region);
      part.bend = make_bend_pairs(ch, topo, *part.smooth);
      if (options.contact != ContactMode::Off) part.contact = make_contact_planes(ch, topo, *part.smooth);
      std::vector<uint32_t> free_index(topo.welded_count(), UINT32_MAX);
      for (size_t i = 0; i < part.smooth->free().size(); ++i) free_index[part.smooth->free()[i]] = uint32_t(i);
      for (uint32_t w : part.regions.triangles) part.region_corner_free.push_back(free_index[w]);
      for (uint32_t w : part.active_tris) part.active_corner_free.push_back(free_index[w]);
      part.free_rest_area = free_areas(part, topo.welded_rest.data());
      impl->uniform.assign(topo.welded_count(), 1.0);
      part.wide = std::make_unique<CorrectorPart>(make_part(c, topo, impl->uniform, sole_joint));
    }
  }
  impl_ = std::move(impl);
}

VolumeCorrector::~VolumeCorrector() = default;

const std::vector<double>& VolumeCorrector::gamma() const { return impl_->gamma; }
const std::vector<std::string>& VolumeCorrector::warnings() const { return impl_->warnings; }
const CorrectionOptions& VolumeCorrector::options() const { return impl_->options; }

VolumeCorrector::Workspace VolumeCorrector::make_workspace() const {
  Workspace ws;
  ws.gradient.assign(size_t(impl_->topo.welded_count()) * 3, 0.0);
  ws.normal.assign(size_t(impl_->topo.welded_count()) * 3, 0.0);
  size_t directions = 0, dense = 0, saved = 0, order = 0;
  for (const CorrectorPart& p : impl_->parts)
    if (p.smooth) {  // the layout of solve_smooth.cpp's SmoothFrame
      const size_t r = p.regions.regions.size();
      directions = std::max(directions, p.smooth->free().size() * (2 * r + 7));
      saved = std::max(saved, p.smooth->free().size() * 3 + p.active_tris.size());
      dense = std::max(dense, r * (r + 6) + p.bend.pairs.size() + 6 * p.contact.joints.size());
      order = std::max(order, 2 * r);
    }
  ws.directions.assign(directions, 0.0);
  ws.dense.assign(dense, 0.0);
  ws.saved.assign(saved, 0.0);
  ws.order.assign(order, 0);
  return ws;
}

CorrectionSkip VolumeCorrector::correct(size_t ci, double target, const Pose& pose, double* welded, Workspace& ws,
                                        double measured) const {
  if (std::abs(target - measured) <= 1e-14 * std::abs(target)) return CorrectionSkip::AtTarget;
  const CorrectorPart& part = impl_->parts[ci];
  switch (impl_->options.method) {
    case CorrectionMethod::Axis: return impl_->solve_axis(part, target, pose, welded, ws);
    case CorrectionMethod::Normal: return impl_->solve_normal(part, target, pose, welded, ws);
    case CorrectionMethod::Smooth: return impl_->solve_smooth(part, target, pose, welded, ws);
    default: return CorrectionSkip::None;
  }
}

CorrectionSkip VolumeCorrector::Impl::admissible(double current, double target) const {
  const double dv = target - current;
  if (std::abs(dv) <= 1e-14 * std::abs(target)) return CorrectionSkip::AtTarget;  // rounding level
  if (target != 0 && (current > 0) != (target > 0)) return CorrectionSkip::SignFlip;
  if (std::abs(dv) > options.max_change * std::abs(target)) return CorrectionSkip::TooLarge;
  return CorrectionSkip::None;
}

double VolumeCorrector::Impl::fixed_volume6(const CorrectorPart& part, const Pose& pose, const double* welded,
                                            const double* o) const {
  double v = volume6_about(part.fixed_tris.data(), part.fixed_tris.size() / 3, welded, o);
  const Instance& inst = ch.instances[size_t(part.instance)];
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

}  // namespace volskin
