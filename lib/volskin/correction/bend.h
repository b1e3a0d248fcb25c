// Weighting that follows the bend: per frame, how much each free vertex's two
// main joints turned relative to each other, so that a blended region that did
// not bend (a tail hanging straight, a straight wrist) takes no correction.
// With R_a, R_b the rotations of the joints' skinning matrices (polar parts),
//   beta = (1 - cos theta) + floor,  cos theta = (trace(R_a^T R_b) - 1) / 2,
// smoothed over the free vertices; `floor` keeps the direction defined (and
// continuous in time) when nothing bends at all.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "correction/smooth_system.h"
#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace volskin {

struct BendPairs {
  std::vector<std::pair<uint32_t, uint32_t>> pairs;  // distinct main-joint pairs of the free vertices
  std::vector<uint32_t> pair_of;                     // per free vertex (SmoothSystem unknown)
  std::vector<uint32_t> neighbour_free;              // per SmoothSystem::neighbours() entry: free index or UINT32_MAX
};

BendPairs make_bend_pairs(const Character& ch, const Topology& topo, const SmoothSystem& sys);

/// beta per free vertex into `beta`; `pair_beta` (pairs.size()) and `tmp`
/// (free count) are scratch. `iterations` Jacobi smoothing steps.
void bend_factors(const BendPairs& b, const SmoothSystem& sys, const Pose& pose, int iterations, double* beta,
                  double* pair_beta, double* tmp);

}  // namespace volskin
