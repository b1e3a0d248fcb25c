#include "correction/joint_regions.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "mesh/volume.h"
#include "rig/skinning.h"
#include "volskin/math.h"

namespace volskin {

std::pair<uint32_t, uint32_t> dominant_joints(const Character& ch, uint32_t v) {
  const MainInfluences m = main_influences(ch, v);
  const uint32_t* j = ch.influence_joints.data() + size_t(v) * size_t(ch.influences_per_vertex);
  const uint32_t a = j[m.first], b = m.second == size_t(ch.influences_per_vertex) ? a : j[m.second];
  return {std::min(a, b), std::max(a, b)};
}

namespace {

void add_shares(const Character& ch, const Topology& topo, uint32_t w, std::vector<double>& share, double& area) {
  const size_t width = size_t(ch.influences_per_vertex);
  const uint32_t v = topo.representative[w];
  for (size_t i = 0; i < width; ++i)
    share[ch.influence_joints[v * width + i]] += topo.vertex_area[w] * ch.influence_weights[v * width + i];
  area += topo.vertex_area[w];
}

}  // namespace

JointRegions make_joint_regions(const Character& ch, const Topology& topo, const Component& c,
                                const std::vector<uint32_t>& free, bool split) {
  JointRegions out;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> key_region;
  std::vector<uint32_t> welded_region(topo.welded_count(), UINT32_MAX);
  for (uint32_t w : free) {
    const auto key = split ? dominant_joints(ch, topo.representative[w]) : std::make_pair(0u, 0u);
    const auto ins = key_region.emplace(key, uint32_t(out.regions.size()));
    if (ins.second) {
      JointRegion r;
      r.joint_a = key.first, r.joint_b = key.second;
      if (!split) r.joint_a = r.joint_b = dominant_joints(ch, topo.representative[w]).first;
      out.regions.push_back(r);
    }
    welded_region[w] = ins.first->second;
    out.vertices.push_back(w);
    out.region_of.push_back(ins.first->second);
  }
  // Centres, joint shares and, per region, the triangles that touch it.
  std::vector<std::vector<double>> share(out.regions.size(), std::vector<double>(size_t(ch.joint_count), 0.0));
  std::vector<double> area(out.regions.size(), 0.0);
  for (uint32_t w : free) {
    JointRegion& r = out.regions[welded_region[w]];
    for (int a = 0; a < 3; ++a) r.centre_rest[a] += topo.vertex_area[w] * topo.welded_rest[size_t(w) * 3 + size_t(a)];
    add_shares(ch, topo, w, share[welded_region[w]], area[welded_region[w]]);
  }
  const uint32_t* tris = topo.component_triangles.data() + size_t(c.first_triangle) * 3;
  for (size_t ri = 0; ri < out.regions.size(); ++ri) {
    JointRegion& r = out.regions[ri];
    r.area = area[ri];
    for (int a = 0; a < 3; ++a) r.centre_rest[a] = area[ri] > 0 ? r.centre_rest[a] / area[ri] : 0;
    for (size_t j = 0; j < share[ri].size(); ++j)
      if (share[ri][j] != 0 && area[ri] > 0) r.shares.emplace_back(uint32_t(j), share[ri][j] / area[ri]);
    r.first_triangle = uint32_t(out.corner_share.size());
    for (uint32_t t = 0; t < c.triangle_count; ++t) {
      int corners = 0;
      for (int k = 0; k < 3; ++k) corners += welded_region[tris[t * 3 + uint32_t(k)]] == ri;
      if (!corners) continue;
      out.triangles.insert(out.triangles.end(), tris + size_t(t) * 3, tris + size_t(t) * 3 + 3);
      out.corner_share.push_back(corners / 3.0);
    }
    r.triangle_count = uint32_t(out.corner_share.size()) - r.first_triangle;
    r.rest_volume6 = region_cone_volume6(out, r, topo.welded_rest.data(), r.centre_rest);
  }
  return out;
}

double region_cone_volume6(const JointRegions& rs, const JointRegion& r, const double* pos, const double* o) {
  double v = 0;
  for (uint32_t t = r.first_triangle; t < r.first_triangle + r.triangle_count; ++t)
    v += rs.corner_share[t] * volume6_about(rs.triangles.data() + size_t(t) * 3, 1, pos, o);
  return v;
}

void region_centroids(const JointRegions& rs, const Topology& topo, const double* welded, double* centres) {
  const size_t nr = rs.regions.size();
  std::fill(centres, centres + nr * 3, 0.0);
  for (size_t i = 0; i < rs.vertices.size(); ++i) {
    const uint32_t w = rs.vertices[i];
    double* c = centres + size_t(rs.region_of[i]) * 3;
    for (int a = 0; a < 3; ++a) c[a] += topo.vertex_area[w] * welded[size_t(w) * 3 + size_t(a)];
  }
  for (size_t r = 0; r < nr; ++r) {
    const double area = rs.regions[r].area;
    for (int a = 0; a < 3; ++a) centres[r * 3 + size_t(a)] = area > 0 ? centres[r * 3 + size_t(a)] / area : 0;
  }
}

double region_target6(const JointRegion& r, const Pose& pose) {
  double scale = 1.0;  // as TargetVolumes: exactly 1 for rigid motions
  for (const auto& [joint, share] : r.shares) scale += share * (det3(pose.joint_matrices.data() + size_t(joint) * 12) - 1);
  return r.rest_volume6 * scale;
}

void region_deficits6(const JointRegions& rs, const Topology& topo, const Pose& pose, const double* welded,
                      double* centres, double* deficit6) {
  region_centroids(rs, topo, welded, centres);
  for (size_t i = 0; i < rs.regions.size(); ++i)
    deficit6[i] = region_target6(rs.regions[i], pose) - region_cone_volume6(rs, rs.regions[i], welded, centres + i * 3);
}

void share_deficit(const double* d, size_t n, double total6, double negligible, double* share6) {
  double sum = 0, magnitude = 0;
  for (size_t i = 0; i < n; ++i) sum += d[i], magnitude += std::abs(d[i]);
  for (size_t i = 0; i < n; ++i)
    share6[i] = magnitude > negligible ? d[i] + (total6 - sum) * std::abs(d[i]) / magnitude : total6 / double(n);
}

}  // namespace volskin
