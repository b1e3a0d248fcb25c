// Volume of closed triangle meshes by the divergence theorem,
// V = 1/6 sum p1 . (p2 x p3), and the per-frame target volume.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace volskin {

/// Signed volume of `count` triangles (index triples into `positions`, 3 doubles
/// per vertex). Coordinates are taken relative to the first vertex: the volume
/// of a closed mesh does not depend on the origin, and relative coordinates keep
/// full precision for a character far from the world origin.
double signed_volume(const uint32_t* triangles, size_t count, const double* positions);

/// 6 x the signed volume of the triangles with coordinates relative to
/// `origin` (3 doubles); for a closed mesh, any origin gives the same value.
double volume6_about(const uint32_t* triangles, size_t count, const double* positions, const double* origin);

/// signed_volume of closed or open component `c` of `topo` (caps included),
/// `welded`: 3 doubles per welded vertex.
double component_volume(const Topology& topo, const Component& c, const double* welded);

/// det of the 3x3 linear part of every joint's skinning matrix; `dets` has
/// ch.joint_count entries.
void joint_determinants(const Character& ch, const Pose& pose, double* dets);

/// The target volume of component `c` is its rest volume times the
/// area-weighted mean over its vertices of sum_j w_j det(A_j): rigid motions
/// leave it at the rest volume, joint scale keys scale it. Precomputed here as
/// pairs (joint, share) with share = sum over its vertices of area * w_j /
/// total area, so that target = rest_volume * sum share * det(A_j) costs one
/// term per joint.
std::vector<std::pair<uint32_t, double>> joint_area_shares(const Character& ch, const Topology& topo, size_t c);

}  // namespace volskin
