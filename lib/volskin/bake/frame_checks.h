// A frame's numbers checked before they are measured or written: a joint
// transform or a skinned coordinate that is not finite, or so large that the
// volumes (cubic in the coordinates) or the corrector's gradients (quartic)
// would overflow, is bad input -- never handed to CGAL (whose exact arithmetic
// traps on infinity) or written out as "inf".
#pragma once

#include <cstdint>
#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"

namespace volskin {

/// Largest magnitude of a transform entry or a coordinate: 1e60 keeps volumes
/// below 1e181 and the corrector's sums of squared gradients below 1e241 per
/// vertex, far from a double's 1.8e308.
constexpr double kMaxMagnitude = 1e60;

/// What the checks need of the character, computed once: the flattened joints
/// that some vertex uses (a joint no vertex follows cannot spoil a frame) and
/// the node of every flattened joint.
struct JointUse {
  std::vector<uint32_t> used;
  std::vector<int> node;
  std::vector<int> skin;  // skin of every flattened joint
};
JointUse joint_use(const Character& ch);

/// Throws InputError when a used joint's skinning matrix has an entry that is
/// not finite or beyond kMaxMagnitude, naming the first node on its path from
/// the root whose global transform leaves the range (the node whose own
/// transform or animation is to blame), or the joint's inverse bind matrix.
void check_joint_transforms(const Character& ch, const Pose& pose, const JointUse& joints, double time);

/// Throws InputError naming the first vertex (and its node) with a coordinate
/// that is not finite or beyond `bound`: "vertex 7 <what> 1e+300 at t = 0.5 s
/// (<why>)".
void check_coordinates(const Character& ch, const double* positions, double bound, double time, const char* what,
                       const char* why);

}  // namespace volskin
