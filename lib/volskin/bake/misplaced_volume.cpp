#include "bake/misplaced_volume.h"

#include <cmath>

namespace volskin {

MisplacedVolume::MisplacedVolume(const Character& ch, const Topology& topo) : topo_(topo) {
  for (uint32_t ci : topo.closed_components) {
    const Component& c = topo.components[ci];
    const std::vector<uint32_t> vertices(topo.component_vertices.begin() + c.first_vertex,
                                         topo.component_vertices.begin() + c.first_vertex + c.vertex_count);
    parts_.push_back(make_joint_regions(ch, topo, c, vertices, true));
    centres_ = std::max(centres_, parts_.back().regions.size() * 3);
  }
}

double MisplacedVolume::measure(const Pose& pose, const double* lbs, const double* final_positions,
                                double* centres) const {
  double wrong = 0, lost = 0;
  for (const JointRegions& rs : parts_) {
    region_centroids(rs, topo_, lbs, centres);
    for (size_t r = 0; r < rs.regions.size(); ++r) {
      const JointRegion& region = rs.regions[r];
      const double rest = region_target6(region, pose);
      wrong += std::abs(region_cone_volume6(rs, region, final_positions, centres + r * 3) - rest);
      lost += std::abs(region_cone_volume6(rs, region, lbs, centres + r * 3) - rest);
    }
  }
  return lost > 0 ? wrong / lost : NAN;
}

}  // namespace volskin
