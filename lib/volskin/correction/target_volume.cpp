#include "correction/target_volume.h"

#include <stdexcept>

#include "rig/skinning.h"
#include "volskin/errors.h"

namespace volskin {

void joint_determinants(const Character& ch, const Pose& pose, double* dets) {
  for (int j = 0; j < ch.joint_count; ++j) dets[j] = det3(pose.joint_matrices.data() + size_t(j) * 12);
}

std::vector<std::pair<uint32_t, double>> joint_area_shares(const Character& ch, const Topology& topo, size_t ci) {
  const Component& c = topo.components[ci];
  const size_t width = size_t(ch.influences_per_vertex);
  std::vector<double> share(size_t(ch.joint_count), 0.0);
  double area = 0;
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    const uint32_t w = topo.component_vertices[c.first_vertex + k];
    const uint32_t v = topo.representative[w];
    for (size_t i = 0; i < width; ++i)
      share[ch.influence_joints[v * width + i]] += topo.vertex_area[w] * ch.influence_weights[v * width + i];
    area += topo.vertex_area[w];
  }
  std::vector<std::pair<uint32_t, double>> out;
  for (size_t j = 0; j < share.size(); ++j)
    if (share[j] != 0) out.emplace_back(uint32_t(j), share[j] / area);
  if (out.empty() || !(area > 0)) return {};  // no area: the rest volume stands
  return out;
}

TargetVolumes::TargetVolumes(const Character& ch, const Topology& topo, ReferenceVolume reference,
                             std::vector<double> first_frame_volumes)
    : ch_(ch), topo_(topo), reference_(reference), first_frame_(std::move(first_frame_volumes)) {
  if (reference == ReferenceVolume::FirstFrame && first_frame_.size() != topo.closed_components.size())
    throw InternalError("TargetVolumes: the first-frame reference needs one volume per closed component");
  for (uint32_t ci : topo.closed_components) shares_.push_back(joint_area_shares(ch, topo, ci));
}

TargetVolumes::Workspace TargetVolumes::make_workspace() const {
  Workspace ws;
  ws.dets.resize(size_t(ch_.joint_count));
  ws.morphed_rest.resize(size_t(topo_.welded_count()) * 3);
  return ws;
}

double TargetVolumes::target(size_t i, const Pose& pose, Workspace& ws) const {
  const Component& c = topo_.components[topo_.closed_components[i]];
  switch (reference_) {
    case ReferenceVolume::Bind: return c.rest_volume;
    case ReferenceVolume::FirstFrame: return first_frame_[i];
    default: break;
  }
  // 1 + sum share_j (det_j - 1), not sum share_j det_j: the shares sum to 1
  // only up to rounding, and rigid motions (det 1) must keep the rest volume exactly.
  double mean_det = 1.0;
  for (const auto& [joint, share] : shares_[i]) mean_det += share * (ws.dets[joint] - 1);
  // Morphed: blend shapes are deliberate shape changes, like scale keys, so
  // the reference follows the morphed bind mesh.
  return (reference_ == ReferenceVolume::Morphed ? morphed_rest_volume(c, pose, ws) : c.rest_volume) * mean_det;
}

double TargetVolumes::morphed_rest_volume(const Component& c, const Pose& pose, Workspace& ws) const {
  const Instance& inst = ch_.instances[size_t(c.instance)];
  const double* mw = pose.morph_weights.data() + pose.morph_offset[size_t(c.instance)];
  bool any = false;
  for (int t = 0; t < inst.morph_target_count; ++t) any |= mw[t] != 0;
  if (!any) return c.rest_volume;
  for (uint32_t k = 0; k < c.vertex_count; ++k) {
    const uint32_t w = topo_.component_vertices[c.first_vertex + k];
    double* p = ws.morphed_rest.data() + size_t(w) * 3;
    for (int a = 0; a < 3; ++a) p[a] = topo_.welded_rest[size_t(w) * 3 + size_t(a)];
    add_morph_deltas(inst, mw, topo_.representative[w] - inst.first_vertex, p);
  }
  return component_volume(topo_, c, ws.morphed_rest.data());
}

}  // namespace volskin
