// The volume each closed component is held to in a frame (ReferenceVolume).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace volskin {

/// det of the 3x3 linear part of every joint's skinning matrix; `dets` has
/// ch.joint_count entries.
void joint_determinants(const Character& ch, const Pose& pose, double* dets);

/// The scaled target of component `c` is its rest volume times the
/// area-weighted mean over its vertices of sum_j w_j det(A_j): rigid motions
/// leave it at the rest volume, joint scale keys scale it. Precomputed here as
/// pairs (joint, share) with share = sum over its vertices of area * w_j /
/// total area, so that target = rest_volume * sum share * det(A_j) costs one
/// term per joint.
std::vector<std::pair<uint32_t, double>> joint_area_shares(const Character& ch, const Topology& topo, size_t c);

/// Per-frame targets of every closed component, from what was precomputed at rest.
class TargetVolumes {
public:
  /// `first_frame_volumes`: one per closed component, for ReferenceVolume::FirstFrame.
  /// `ch` and `topo` must outlive the object.
  TargetVolumes(const Character& ch, const Topology& topo, ReferenceVolume reference,
                std::vector<double> first_frame_volumes = {});

  struct Workspace {
    std::vector<double> dets;          // per joint
    std::vector<double> morphed_rest;  // 3 per welded vertex
  };
  Workspace make_workspace() const;

  /// Target of closed component `i` (topo.closed_components order) in the
  /// frame posed by `pose`; `ws.dets` must hold joint_determinants of that pose.
  double target(size_t i, const Pose& pose, Workspace& ws) const;

private:
  double morphed_rest_volume(const Component& c, const Pose& pose, Workspace& ws) const;

  const Character& ch_;
  const Topology& topo_;
  ReferenceVolume reference_;
  std::vector<double> first_frame_;
  std::vector<std::vector<std::pair<uint32_t, double>>> shares_;  // per closed component
};

}  // namespace volskin
