// Contact at a bent joint: where the two sides of a bend meet (the inside of
// an elbow, the back of a knee), plain skinning pushes each side's skin
// through the other's. Per parent-child joint pair, the frame's contact
// surface is the bisecting plane through the child joint: normal
// normalise(R_parent a + R_child b), a and b the two bones' rest directions,
// so it turns by half the bend. A free vertex keeps the side of that plane it has at
// rest: one that crossed is put back on the plane before the volume solve, and
// takes no share of the correction, so the exact volume step returns the
// squeezed volume as a bulge elsewhere instead of pushing it back through.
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
  double band = 0;                    // the width of the share's ramp before the plane: a tenth of the parent bone
};

struct ContactPlanes {
  std::vector<ContactJoint> joints;  // distinct parent-child pairs among the free vertices' main joints
  std::vector<uint32_t> joint_of;    // per free vertex: index into joints, or UINT32_MAX (no such pair)
  std::vector<int8_t> side;          // per free vertex: +1 child side of the rest plane, -1 parent side
};

ContactPlanes make_contact_planes(const Character& ch, const Topology& topo, const SmoothSystem& sys);

/// Puts the free vertices that crossed their joint's plane back on it
/// (`welded`, in place) and writes per free vertex its share's factor into
/// `scale`: 0 on the plane, rising linearly to 1 at ContactJoint::band before
/// it (a vertex nearing contact takes less, so nothing jumps when it arrives). `planes`: 6 per contact joint, scratch. Returns how many moved.
size_t project_contacts(const ContactPlanes& c, const SmoothSystem& sys, const Pose& pose, double* welded,
                        double* scale, double* planes);

}  // namespace volskin
