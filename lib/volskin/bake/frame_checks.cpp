#include "bake/frame_checks.h"

#include <cmath>
#include <cstdio>

#include "core/strings.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

bool in_range(const double* v, size_t n, double bound) {
  for (size_t i = 0; i < n; ++i)
    if (!(std::abs(v[i]) <= bound)) return false;  // NaN fails too
  return true;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// The entry that is out of range, for the message.
double worst(const double* v, size_t n) {
  double w = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return v[i];
    if (std::abs(v[i]) > std::abs(w)) w = v[i];
  }
  return w;
}

std::string node_field(const Character& ch, int node) {
  const std::string& name = ch.nodes[size_t(node)].name;
  return field_index("nodes", size_t(node)) + (name.empty() ? "" : " '" + name + "'");
}

std::string at_time(double time) { return "at t = " + number(time) + " s"; }

}  // namespace

JointUse joint_use(const Character& ch) {
  JointUse u;
  std::vector<char> used(size_t(ch.joint_count), 0);
  for (size_t i = 0; i < ch.influence_weights.size(); ++i)
    if (ch.influence_weights[i] != 0) used[ch.influence_joints[i]] = 1;
  for (size_t j = 0; j < used.size(); ++j)
    if (used[j]) u.used.push_back(uint32_t(j));
  for (size_t s = 0; s < ch.skins.size(); ++s)
    for (int node : ch.skins[s].joints) {
      u.node.push_back(node);
      u.skin.push_back(int(s));
    }
  return u;
}

void check_joint_transforms(const Character& ch, const Pose& pose, const JointUse& joints, double time) {
  for (uint32_t j : joints.used) {
    const double* m = pose.joint_matrices.data() + size_t(j) * 12;
    if (in_range(m, 12, kMaxMagnitude)) continue;
    // The node to blame: the first on the path from the root down to the joint
    // whose global transform is out of range.
    std::vector<int> path;
    for (int n = joints.node[j]; n >= 0; n = ch.nodes[size_t(n)].parent) path.push_back(n);
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const Mat4& g = pose.global[size_t(*it)];
      if (!in_range(g.data(), 16, kMaxMagnitude))
        throw InputError(ch.source, node_field(ch, *it),
                         "its global transform " + at_time(time) + " has an entry of " + number(worst(g.data(), 16)) +
                             ", beyond the " + number(kMaxMagnitude) +
                             " volskin computes with (its translation, rotation, scale or matrix, or their animation)");
    }
    const int s = joints.skin[j];
    const size_t local = size_t(j) - size_t(ch.skins[size_t(s)].joint_offset);
    throw InputError(ch.source, field_index("skins", size_t(s)) + ".inverseBindMatrices[" + std::to_string(local) + "]",
                     "times the global transform of joint " + node_field(ch, joints.node[j]) + " " + at_time(time) +
                         " gives an entry of " + number(worst(m, 12)) + ", beyond the " + number(kMaxMagnitude) +
                         " volskin computes with");
  }
}

void check_coordinates(const Character& ch, const double* positions, double bound, double time, const char* what,
                       const char* why) {
  const size_t n = size_t(ch.vertex_count());
  if (in_range(positions, n * 3, bound)) return;
  size_t v = 0;
  while (in_range(positions + v * 3, 3, bound)) ++v;
  const Instance* inst = &ch.instances.front();
  for (const Instance& i : ch.instances)
    if (v >= i.first_vertex && v < size_t(i.first_vertex) + i.vertex_count) inst = &i;
  throw InputError(ch.source, node_field(ch, inst->node),
                   "vertex " + std::to_string(v - inst->first_vertex) + " " + what + " " +
                       number(worst(positions + v * 3, 3)) + " " + at_time(time) + " (" + why + ")");
}

}  // namespace volskin
