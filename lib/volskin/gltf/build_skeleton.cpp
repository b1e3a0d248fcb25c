// glTF nodes (TRS or matrix, hierarchy, cycles refused) and skins (joints,
// inverse bind matrices, identity when absent, refused when singular).
#include <algorithm>
#include <cmath>
#include <set>

#include "core/strings.h"
#include "gltf/character_builder.h"

namespace volskin {
namespace {

std::string idx(const char* array, size_t i) { return field_index(array, i); }

}  // namespace

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

void CharacterBuilder::read_nodes() {
  const size_t n = model.nodes.size();
  ch.nodes.resize(n);
  for (size_t i = 0; i < n; ++i) read_node_transform(i);
  link_children();
  // Parents before children; a node never reached from a root sits on a cycle.
  std::vector<int> stack;
  for (size_t i = n; i-- > 0;)
    if (ch.nodes[i].parent < 0) stack.push_back(int(i));
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    ch.node_order.push_back(v);
    const auto& kids = ch.nodes[size_t(v)].children;
    for (size_t k = kids.size(); k-- > 0;) stack.push_back(kids[k]);
  }
  if (ch.node_order.size() != n) {
    std::vector<char> seen(n, 0);
    for (int v : ch.node_order) seen[size_t(v)] = 1;
    for (size_t i = 0; i < n; ++i)
      if (!seen[i]) fail(idx("nodes", i) + ".children", "node " + std::to_string(i) + " is part of a cycle in the node hierarchy");
  }
}

void CharacterBuilder::read_node_transform(size_t i) {
  const auto& src = model.nodes[i];
  Node& dst = ch.nodes[i];
  const std::string f = idx("nodes", i);
  dst.name = src.name;
  dst.mesh = src.mesh;
  dst.skin = src.skin;
  if (src.mesh >= 0 && size_t(src.mesh) >= model.meshes.size())
    fail(f + ".mesh", "mesh " + std::to_string(src.mesh) + " does not exist (" +
                          std::to_string(model.meshes.size()) + " meshes)");
  if (src.skin >= 0 && size_t(src.skin) >= model.skins.size())
    fail(f + ".skin", "skin " + std::to_string(src.skin) + " does not exist (" +
                          std::to_string(model.skins.size()) + " skins)");
  if (!src.matrix.empty()) {
    if (src.matrix.size() != 16) fail(f + ".matrix", "must have 16 numbers");
    if (!all_finite(src.matrix)) fail(f + ".matrix", "contains NaN or infinity");
    dst.has_matrix = true;
    std::copy(src.matrix.begin(), src.matrix.end(), dst.matrix.begin());
    if (std::abs(dst.matrix[3]) > 1e-6 || std::abs(dst.matrix[7]) > 1e-6 ||
        std::abs(dst.matrix[11]) > 1e-6 || std::abs(dst.matrix[15] - 1) > 1e-6)
      fail(f + ".matrix", "is not an affine transform (last row must be 0 0 0 1)");
    dst.matrix[3] = dst.matrix[7] = dst.matrix[11] = 0;
    dst.matrix[15] = 1;
  }
  if (!src.translation.empty()) {
    if (src.translation.size() != 3 || !all_finite(src.translation))
      fail(f + ".translation", "must be 3 finite numbers");
    dst.translation = {src.translation[0], src.translation[1], src.translation[2]};
  }
  if (!src.rotation.empty()) {
    if (src.rotation.size() != 4 || !all_finite(src.rotation))
      fail(f + ".rotation", "must be 4 finite numbers");
    const Quat q{src.rotation[0], src.rotation[1], src.rotation[2], src.rotation[3]};
    if (!(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w > 0))
      fail(f + ".rotation", "is a zero quaternion");
    dst.rotation = normalized(q);
  }
  if (!src.scale.empty()) {
    if (src.scale.size() != 3 || !all_finite(src.scale))
      fail(f + ".scale", "must be 3 finite numbers");
    dst.scale = {src.scale[0], src.scale[1], src.scale[2]};
  }
  if (dst.has_matrix && (!src.translation.empty() || !src.rotation.empty() || !src.scale.empty()))
    ch.warnings.push_back(f + ": has both matrix and TRS; the matrix is used");
}

void CharacterBuilder::link_children() {
  const size_t n = ch.nodes.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& kids = model.nodes[i].children;
    for (size_t k = 0; k < kids.size(); ++k) {
      const int c = kids[k];
      const std::string f = idx("nodes", i) + "." + idx("children", k);
      if (c < 0 || size_t(c) >= n)
        fail(f, "node " + std::to_string(c) + " does not exist (" + std::to_string(n) + " nodes)");
      if (size_t(c) == i) fail(f, "node " + std::to_string(c) + " is its own child (a cycle)");
      if (ch.nodes[size_t(c)].parent >= 0)
        fail(f, "node " + std::to_string(c) + " already has parent " +
                    std::to_string(ch.nodes[size_t(c)].parent) +
                    " (a node has at most one parent; this may be a cycle)");
      ch.nodes[size_t(c)].parent = int(i);
      ch.nodes[i].children.push_back(c);
    }
  }
}

void CharacterBuilder::read_skins() {
  int offset = 0;
  for (size_t s = 0; s < model.skins.size(); ++s) {
    const auto& src = model.skins[s];
    const std::string f = idx("skins", s);
    Skin skin;
    skin.name = src.name;
    if (src.joints.empty()) fail(f + ".joints", "the skin has no joints");
    std::set<int> unique;
    for (size_t j = 0; j < src.joints.size(); ++j) {
      const int node = src.joints[j];
      if (node < 0 || size_t(node) >= ch.nodes.size())
        fail(f + "." + idx("joints", j), "node " + std::to_string(node) + " does not exist (" +
                                             std::to_string(ch.nodes.size()) + " nodes)");
      if (!unique.insert(node).second)
        fail(f + "." + idx("joints", j), "node " + std::to_string(node) + " is listed twice");
      skin.joints.push_back(node);
    }
    read_inverse_bind_matrices(s, skin);
    skin.joint_offset = offset;
    offset += int(skin.joints.size());
    ch.skins.push_back(std::move(skin));
  }
  ch.joint_count = offset;
}

void CharacterBuilder::read_inverse_bind_matrices(size_t s, Skin& skin) {
  const auto& src = model.skins[s];
  const std::string f = idx("skins", s);
  skin.inverse_bind.assign(skin.joints.size(), identity4());
  if (src.inverseBindMatrices < 0) return;
  // Implicit zero matrices (no bufferView) are not invertible: refused before
  // they are expanded.
  const AccessorShape shape = accessor_shape(model, src.inverseBindMatrices, file, f + ".inverseBindMatrices");
  if (shape.held < std::min(shape.count, skin.joints.size()))
    fail(f + ".inverseBindMatrices", "accessors[" + std::to_string(src.inverseBindMatrices) +
                                         "] has no bufferView: its matrices would be zero, which is not invertible");
  const AccessorData ibm = read_accessor(model, src.inverseBindMatrices, file, f + ".inverseBindMatrices");
  if (ibm.components != 16 || ibm.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
    fail(f + ".inverseBindMatrices", "must be a MAT4 float accessor");
  if (ibm.count < skin.joints.size())
    fail(f + ".inverseBindMatrices", "has " + std::to_string(ibm.count) + " matrices for " +
                                         std::to_string(skin.joints.size()) + " joints");
  for (size_t j = 0; j < skin.joints.size(); ++j) {
    Mat4 m;
    std::copy(ibm.values.begin() + long(j * 16), ibm.values.begin() + long(j * 16 + 16), m.begin());
    const std::string mf = f + ".inverseBindMatrices[" + std::to_string(j) + "]";
    if (!(std::abs(det4(m)) > 0))
      fail(mf, "is not invertible (determinant 0) for joint node " + std::to_string(skin.joints[j]));
    if (std::abs(m[3]) > 1e-5 || std::abs(m[7]) > 1e-5 || std::abs(m[11]) > 1e-5 ||
        std::abs(m[15] - 1) > 1e-5)
      fail(mf, "is not an affine transform (last row must be 0 0 0 1)");
    m[3] = m[7] = m[11] = 0;
    m[15] = 1;
    // Relative test: the 3x3 part's determinant against its column norms.
    double scale = 1;
    for (int c = 0; c < 3; ++c)
      scale *= std::sqrt(m[c * 4] * m[c * 4] + m[c * 4 + 1] * m[c * 4 + 1] + m[c * 4 + 2] * m[c * 4 + 2]);
    const double d = det4(m);
    if (!(scale > 0) || !(std::abs(d) > 1e-12 * scale))
      fail(mf, "is not invertible (determinant " + std::to_string(d) + ") for joint node " +
                   std::to_string(skin.joints[j]));
    skin.inverse_bind[j] = m;
  }
}

std::vector<char> CharacterBuilder::nodes_in_scene() const {
  std::vector<char> in(ch.nodes.size(), 0);
  if (model.scenes.empty()) {
    std::fill(in.begin(), in.end(), 1);
    return in;
  }
  int scene = model.defaultScene;
  if (scene < 0) scene = 0;
  if (size_t(scene) >= model.scenes.size())
    fail("scene", "scene " + std::to_string(scene) + " does not exist (" +
                      std::to_string(model.scenes.size()) + " scenes)");
  std::vector<int> stack;
  const auto& roots = model.scenes[size_t(scene)].nodes;
  for (size_t k = 0; k < roots.size(); ++k) {
    if (roots[k] < 0 || size_t(roots[k]) >= ch.nodes.size())
      fail(idx("scenes", size_t(scene)) + "." + idx("nodes", k),
           "node " + std::to_string(roots[k]) + " does not exist");
    stack.push_back(roots[k]);
  }
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (in[size_t(v)]) continue;
    in[size_t(v)] = 1;
    for (int c : ch.nodes[size_t(v)].children) stack.push_back(c);
  }
  return in;
}

}  // namespace volskin
