// Where the volume went back (the shape issue's `misplaced` measure): each
// closed part split into joint regions (its vertices by their two dominant
// joints), each region's cone volume V_r about its area-weighted centroid c in
// the plain LBS frame, and
//   misplaced = sum_r |V_r(final) - V_r(rest)| / sum_r |V_r(LBS) - V_r(rest)|,
// V_r(rest) the bind mesh's about its rest centroid, scaled as the targets are
// (exactly the rest value for rigid joints). 0: every region got back what it
// lost; 1: as wrong as plain LBS. Invariant under each region's rigid motion.
#pragma once

#include <vector>

#include "correction/joint_regions.h"
#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace volskin {

class MisplacedVolume {
public:
  MisplacedVolume(const Character& ch, const Topology& topo);

  /// `lbs` and `final_positions`: welded positions (3 per welded vertex).
  /// `centres`: scratch of centre_count() doubles. NaN when plain LBS lost
  /// nothing in any region.
  double measure(const Pose& pose, const double* lbs, const double* final_positions, double* centres) const;
  size_t centre_count() const { return centres_; }

private:
  const Topology& topo_;
  std::vector<JointRegions> parts_;  // per closed component
  size_t centres_ = 0;
};

}  // namespace volskin
