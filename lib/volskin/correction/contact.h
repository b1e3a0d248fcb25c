// Contact at a bent joint: where the two sides of a bend meet (the inside of
// an elbow, the back of a knee), plain skinning pushes each side's skin
// through the other's. Per parent-child joint pair, the frame's contact
// surface is the bisecting plane through the child joint: normal
// normalise(R_parent a + R_child b), a and b the two bones' rest directions,
// so it turns by half the bend. A free vertex keeps the side of that plane it has at
// rest. Its share of the correction falls as it nears the plane (from its rest
// distance, so a straight or twisted limb keeps every share), to nothing a
// twentieth of a bone closer: the bulge does not push a meeting side through the
// other (ContactMode::Spare). With ContactMode::Plane one that crossed is also
// put back on the plane before the volume solve, so the squeezed volume counts
// in the deficit and the exact step returns it as a bulge elsewhere.
#pragma once

#include <cstdint>
#include <vector>

#include "correction/smooth_system.h"
#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace volskin {

struct ContactJoint {
  uint32_t parent = 0, child = 0;  // flattened joints
  double origin_rest[3] = {0, 0, 0};  // the child joint's bind position
  double parent_axis[3] = {0, 0, 0};  // the parent bone's bind direction (unit), to the child joint
  double child_axis[3] = {0, 0, 0};   // the child bone's (unit)
  double band = 0;                    // the width of the share's ramp before the plane: a twentieth of the parent bone
};

struct ContactPlanes {
  std::vector<ContactJoint> joints;  // distinct parent-child pairs among the free vertices' main joints
  std::vector<uint32_t> joint_of;    // per free vertex: index into joints, or UINT32_MAX (no such pair)
  std::vector<int8_t> side;          // per free vertex: +1 child side of the rest plane, -1 parent side
  std::vector<double> rest_ahead;    // per free vertex: its rest distance to the plane, at most the band
};

ContactPlanes make_contact_planes(const Character& ch, const Topology& topo, const SmoothSystem& sys);

/// Writes per free vertex its share's factor into `scale`: 1 at its rest
/// distance to its joint's plane (or farther), falling linearly to 0 one
/// ContactJoint::band closer (continuous in time: nothing jumps when a vertex
/// arrives). With `project`, the free vertices that crossed their plane are
/// put back on it (`welded`, in place) and take 0. `planes`: 6 per contact
/// joint, scratch. Returns how many were put back.
size_t contact_shares(const ContactPlanes& c, const SmoothSystem& sys, const Pose& pose, bool project,
                      double* welded, double* scale, double* planes);

}  // namespace volskin
