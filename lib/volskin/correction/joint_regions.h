// Local volume (--constraint region): a closed part's free vertices split into
// joint regions by their two dominant joints, so that volume lost at a joint is
// restored at that joint. Per frame each region's own loss is measured as the
// change of its cone volume seen from a centre that moves with its two joints
// (invariant when they did not bend relative to each other), and the part's
// exact deficit is shared out in proportion: a region whose joints did not bend
// gets (almost) nothing, and the part's total stays exact.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace volskin {

struct JointRegion {
  uint32_t joint_a = 0, joint_b = 0;  // its two dominant joints (equal: one joint)
  double centre_rest[3] = {0, 0, 0};  // area-weighted rest centroid of its vertices
  double rest_volume6 = 0;            // 6 x its cone volume at rest
  std::vector<std::pair<uint32_t, double>> shares;  // joint area shares (scale-aware target)
  uint32_t first_triangle = 0, triangle_count = 0;  // into JointRegions::triangles
};

struct JointRegions {
  std::vector<uint32_t> region_of;  // per free vertex (SmoothSystem unknown): its region
  std::vector<JointRegion> regions;
  std::vector<uint32_t> triangles;  // welded triples touching each region, grouped by region
  std::vector<double> corner_share; // per such triangle: corners in the region / 3
};

/// Regions of closed component `c` over `free` (welded ids). One region when
/// `split` is false.
JointRegions make_joint_regions(const Character& ch, const Topology& topo, const Component& c,
                                const std::vector<uint32_t>& free, bool split);

/// 6 x (target - cone volume) of every region in the frame posed by `pose`;
/// `welded` the frame's welded positions.
void region_deficits6(const JointRegions& r, const Pose& pose, const double* welded, double* deficit6);

/// Shares the part's exact deficit `total6` among the regions in proportion to
/// their own changes in the same direction, max(0, d_r sign(total6)): the shares
/// sum to total6, and a region with no loss of its own (or a gain while the part
/// lost) gets none. When no region's change exceeds `negligible`, the shares are equal.
void share_deficit(const double* deficit6, size_t regions, double total6, double negligible, double* share6);

}  // namespace volskin
