#include "correction/contact.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "correction/joint_regions.h"
#include "rig/skinner.h"

namespace volskin {
namespace {

// The share's ramp, in parent bone lengths: 0.05 was chosen on the real characters and the tubes
// (README, Shape): 0.1 adds 2 crossing pairs on Fox Run, 0.2 and 0.35 fold the elbow 10 times, not 4.
constexpr double kBand = 0.05;

// Flattened joint -> its node, and node -> flattened joint of the same skin.
struct JointNodes {
  std::vector<int> node_of;
  std::vector<int> skin_of;
};

JointNodes joint_nodes(const Character& ch) {
  JointNodes j;
  j.node_of.assign(size_t(ch.joint_count), -1);
  j.skin_of.assign(size_t(ch.joint_count), -1);
  for (size_t s = 0; s < ch.skins.size(); ++s)
    for (size_t k = 0; k < ch.skins[s].joints.size(); ++k) {
      j.node_of[size_t(ch.skins[s].joint_offset) + k] = ch.skins[s].joints[k];
      j.skin_of[size_t(ch.skins[s].joint_offset) + k] = int(s);
    }
  return j;
}

bool unit_between(const double* from, const double* to, double* out) {
  double len = 0;
  for (int k = 0; k < 3; ++k) out[k] = to[k] - from[k], len += out[k] * out[k];
  len = std::sqrt(len);
  for (int k = 0; k < 3; ++k) out[k] = len > 0 ? out[k] / len : 0;
  return len > 0;
}

// The bind position of a flattened joint: the translation of its inverse bind matrix's inverse.
bool bind_position(const Character& ch, const JointNodes& jn, uint32_t joint, double* out) {
  const Skin& skin = ch.skins[size_t(jn.skin_of[joint])];
  Mat4 bind;
  if (!invert_affine(skin.inverse_bind[joint - uint32_t(skin.joint_offset)], bind)) return false;
  out[0] = bind[12], out[1] = bind[13], out[2] = bind[14];
  return true;
}

// The joint of the same skin bound to `node`, or -1.
int joint_at(const Character& ch, int skin, int node) {
  const Skin& s = ch.skins[size_t(skin)];
  for (size_t k = 0; k < s.joints.size(); ++k)
    if (s.joints[k] == node) return s.joint_offset + int(k);
  return -1;
}

// The contact joint for the pair {a, b} when one is the other's parent node.
bool make_joint(const Character& ch, const JointNodes& jn, uint32_t a, uint32_t b, ContactJoint& out) {
  if (a == b || jn.skin_of[a] != jn.skin_of[b] || jn.node_of[a] < 0 || jn.node_of[b] < 0) return false;
  if (ch.nodes[size_t(jn.node_of[a])].parent == jn.node_of[b]) std::swap(a, b);
  if (ch.nodes[size_t(jn.node_of[b])].parent != jn.node_of[a]) return false;
  // A chain's joint only (an elbow, a knee): at a branching parent (a pelvis,
  // a chest) the two sides do not meet across one plane.
  if (ch.nodes[size_t(jn.node_of[a])].children.size() != 1) return false;
  out.parent = a, out.child = b;
  double parent_at[3], next_at[3];
  if (!bind_position(ch, jn, b, out.origin_rest) || !bind_position(ch, jn, a, parent_at)) return false;
  // The two bones' bind directions: the parent's to the child joint, the
  // child's to its only joint child (else it continues the parent's). A
  // limb bent at rest (a fox's hock) has its rest plane bisect them too.
  const Node& child = ch.nodes[size_t(jn.node_of[b])];
  const int next = child.children.size() == 1 ? joint_at(ch, jn.skin_of[b], child.children[0]) : -1;
  if (!unit_between(parent_at, out.origin_rest, out.parent_axis)) return false;
  if (!(next >= 0 && bind_position(ch, jn, uint32_t(next), next_at) && unit_between(out.origin_rest, next_at, out.child_axis)))
    for (int k = 0; k < 3; ++k) out.child_axis[k] = out.parent_axis[k];
  double len = 0;
  for (int k = 0; k < 3; ++k) len += (out.origin_rest[k] - parent_at[k]) * (out.origin_rest[k] - parent_at[k]);
  len = std::sqrt(len);
  out.band = kBand * len;
  return true;
}

void rotate3(const double* r, const double* v, double* out) {  // r: 3x3 column-major
  for (int k = 0; k < 3; ++k) out[k] = r[k] * v[0] + r[3 + k] * v[1] + r[6 + k] * v[2];
}

}  // namespace

ContactPlanes make_contact_planes(const Character& ch, const Topology& topo, const SmoothSystem& sys) {
  ContactPlanes c;
  const JointNodes jn = joint_nodes(ch);
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> index;
  for (uint32_t w : sys.free()) {
    const uint32_t v = topo.representative[w];
    const auto key = dominant_joints(ch, v);
    auto it = index.find(key);
    if (it == index.end()) {
      ContactJoint j;
      const bool ok = make_joint(ch, jn, key.first, key.second, j);
      it = index.emplace(key, ok ? uint32_t(c.joints.size()) : UINT32_MAX).first;
      if (ok) c.joints.push_back(j);
    }
    c.joint_of.push_back(it->second);
    int8_t side = 0;
    double rest_ahead = 0;
    if (it->second != UINT32_MAX) {
      const ContactJoint& j = c.joints[it->second];
      const double* p = ch.rest_positions.data() + size_t(v) * 3;
      double d = 0, len = 0;
      for (int k = 0; k < 3; ++k) {
        d += (p[k] - j.origin_rest[k]) * (j.parent_axis[k] + j.child_axis[k]);
        len += (j.parent_axis[k] + j.child_axis[k]) * (j.parent_axis[k] + j.child_axis[k]);
      }
      side = d >= 0 ? 1 : -1;
      rest_ahead = len > 0 ? std::min(std::abs(d) / std::sqrt(len), j.band) : j.band;
    }
    c.side.push_back(side);
    c.rest_ahead.push_back(rest_ahead);
  }
  return c;
}

size_t contact_shares(const ContactPlanes& c, const SmoothSystem& sys, const Pose& pose, bool project,
                      double* welded, double* scale, double* planes) {
  for (size_t j = 0; j < c.joints.size(); ++j) {
    const ContactJoint& cj = c.joints[j];
    const double* mc = pose.joint_matrices.data() + size_t(cj.child) * 12;
    double rp[9], rc[9], s[9], np[3], nc[3];
    polar_decomposition(pose.joint_matrices.data() + size_t(cj.parent) * 12, rp, s);
    polar_decomposition(mc, rc, s);
    rotate3(rp, cj.parent_axis, np);
    rotate3(rc, cj.child_axis, nc);
    double* plane = planes + j * 6;
    double len = 0;
    for (int k = 0; k < 3; ++k) {
      plane[k] = mc[k] * cj.origin_rest[0] + mc[3 + k] * cj.origin_rest[1] + mc[6 + k] * cj.origin_rest[2] + mc[9 + k];
      plane[3 + k] = np[k] + nc[k];
      len += plane[3 + k] * plane[3 + k];
    }
    len = std::sqrt(len);
    for (int k = 3; k < 6; ++k) plane[k] = len > 0 ? plane[k] / len : 0;  // bent back on itself: no plane
  }
  size_t moved = 0;
  const std::vector<uint32_t>& free = sys.free();
  for (size_t i = 0; i < free.size(); ++i) {
    scale[i] = 1;
    if (c.joint_of[i] == UINT32_MAX) continue;
    const double* plane = planes + size_t(c.joint_of[i]) * 6;
    double* x = welded + size_t(free[i]) * 3;
    double d = 0;
    for (int k = 0; k < 3; ++k) d += (x[k] - plane[k]) * plane[3 + k];
    const double ahead = c.side[i] * d, band = c.joints[c.joint_of[i]].band;
    scale[i] = std::clamp(1 - (c.rest_ahead[i] - ahead) / band, 0.0, 1.0);
    if (!project || ahead >= -1e-12 * band) continue;  // on the plane within rounding (a vertex put there before)
    for (int k = 0; k < 3; ++k) x[k] -= d * plane[3 + k];
    scale[i] = 0;
    ++moved;
  }
  return moved;
}

}  // namespace volskin
