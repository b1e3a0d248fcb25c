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
  double area = 0;                    // the sum of its vertices' rest areas
  double rest_volume6 = 0;            // 6 x its cone volume at rest
  std::vector<std::pair<uint32_t, double>> shares;  // joint area shares (scale-aware target)
  uint32_t first_triangle = 0, triangle_count = 0;  // into JointRegions::triangles
};

struct JointRegions {
  std::vector<uint32_t> vertices;   // the welded ids the regions were made of (SmoothSystem's free ones)
  std::vector<uint32_t> region_of;  // per such vertex: its region
  std::vector<JointRegion> regions;
  std::vector<uint32_t> triangles;  // welded triples touching each region, grouped by region
  std::vector<double> corner_share; // per such triangle: corners in the region / 3
};

/// The two largest-weight joints of vertex v (glTF order), smaller index
/// first; a vertex with one joint gets it twice.
std::pair<uint32_t, uint32_t> dominant_joints(const Character& ch, uint32_t v);

/// Regions of closed component `c` over `free` (welded ids). One region when
/// `split` is false.
JointRegions make_joint_regions(const Character& ch, const Topology& topo, const Component& c,
                                const std::vector<uint32_t>& free, bool split);

/// The area-weighted centroid of every region's vertices (3 per region) in the
/// frame `welded`: the cone volumes are taken about it, so that a region moved
/// rigidly keeps its cone volume.
void region_centroids(const JointRegions& r, const Topology& topo, const double* welded, double* centres);

/// 6 x the cone volume of region `r` about `centre`: its triangles' determinants
/// weighted by the share of their corners in the region.
double region_cone_volume6(const JointRegions& rs, const JointRegion& r, const double* welded, const double* centre);

/// The region's rest cone volume scaled as TargetVolumes scales (exactly the
/// rest value for rigid joints), times 6.
double region_target6(const JointRegion& r, const Pose& pose);

/// 6 x (target - cone volume) of every region in the frame posed by `pose`;
/// `welded` the frame's welded positions; `centres` scratch (3 per region).
void region_deficits6(const JointRegions& r, const Topology& topo, const Pose& pose, const double* welded,
                      double* centres, double* deficit6);

/// Shares the part's exact deficit `total6` among the regions: each region's
/// own deficit d_r (it gets back what it lost, or gives back what it gained),
/// plus the rest, total6 - sum d, in proportion to |d_r|: the shares sum to
/// total6. When no region's change exceeds `negligible`, the shares are equal.
void share_deficit(const double* deficit6, size_t regions, double total6, double negligible, double* share6);

}  // namespace volskin
