#include "volskin/gltf_reader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "volskin/accessor.h"
#include "volskin/errors.h"
#include "volskin/file_util.h"
#include "volskin/gltf_diagnose.h"

namespace volskin {
namespace {

std::string idx(const char* array, size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

std::string quoted_name(const std::string& name) { return name.empty() ? "" : " '" + name + "'"; }

// Images are not decoded: volskin only needs geometry. Keeping this a no-op also
// means a missing or corrupt texture never stops a bake.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// Required extensions that change nothing about positions, skinning or animation.
bool extension_is_harmless(const std::string& name) {
  static const char* prefixes[] = {"KHR_materials_", "KHR_texture_", "EXT_texture_",
                                   "KHR_lights_punctual", "KHR_xmp", "KHR_mesh_quantization"};
  for (const char* p : prefixes)
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

constexpr size_t kMaxVertices = size_t(1) << 26;

bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

struct Reader {
  const tinygltf::Model& model;
  const std::string& file;
  Character ch;
  std::vector<int> node_instance;  // node -> instance index or -1

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file, field, problem);
  }

  void read_nodes() {
    const size_t n = model.nodes.size();
    ch.nodes.resize(n);
    for (size_t i = 0; i < n; ++i) {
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

  void read_skins() {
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
      skin.inverse_bind.assign(skin.joints.size(), identity4());
      if (src.inverseBindMatrices >= 0) {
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
      skin.joint_offset = offset;
      offset += int(skin.joints.size());
      ch.skins.push_back(std::move(skin));
    }
    ch.joint_count = offset;
  }

  // Nodes that the (default) scene shows, or all nodes if the file has no scene.
  std::vector<char> nodes_in_scene() const {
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

  struct Influence {
    uint32_t joint;
    double weight;
  };

  void read_instances() {
    const std::vector<char> in_scene = nodes_in_scene();
    node_instance.assign(ch.nodes.size(), -1);
    std::vector<std::vector<Influence>> influences;
    size_t unnormalized = 0;
    for (size_t i = 0; i < ch.nodes.size(); ++i) {
      const Node& node = ch.nodes[i];
      if (node.mesh < 0) continue;
      if (!in_scene[i]) {
        if (node.skin >= 0)
          ch.warnings.push_back(idx("nodes", i) + quoted_name(node.name) +
                                ": skinned mesh is not in the scene that is shown; not baked");
        continue;
      }
      if (node.skin < 0) {
        ch.warnings.push_back(idx("nodes", i) + quoted_name(node.name) +
                              ": mesh without a skin is not baked");
        continue;
      }
      node_instance[i] = int(ch.instances.size());
      Instance inst;
      inst.node = int(i);
      inst.mesh = node.mesh;
      inst.skin = node.skin;
      inst.first_vertex = ch.vertex_count();
      inst.first_triangle = ch.triangle_count();
      read_mesh(inst, influences, unnormalized);
      inst.vertex_count = ch.vertex_count() - inst.first_vertex;
      inst.triangle_count = ch.triangle_count() - inst.first_triangle;
      ch.instances.push_back(std::move(inst));
    }
    if (ch.instances.empty())
      fail("nodes", "no node in the scene has both a mesh and a skin: nothing to skin");

    size_t width = 1;
    for (const auto& v : influences) width = std::max(width, v.size());
    ch.influences_per_vertex = int(width);
    const size_t n = influences.size();
    ch.influence_joints.assign(n * width, 0);
    ch.influence_weights.assign(n * width, 0.0);
    for (size_t v = 0; v < n; ++v)
      for (size_t k = 0; k < influences[v].size(); ++k) {
        ch.influence_joints[v * width + k] = influences[v][k].joint;
        ch.influence_weights[v * width + k] = influences[v][k].weight;
      }
    if (unnormalized)
      ch.warnings.push_back(std::to_string(unnormalized) +
                            " vertices had skin weights that do not sum to 1; they were normalized");
  }

  AccessorData attribute(const tinygltf::Primitive& prim, const std::string& name,
                         const std::string& pf, size_t expected_count) {
    const std::string f = pf + ".attributes." + name;
    AccessorData a = read_accessor(model, prim.attributes.at(name), file, f);
    if (expected_count && a.count != expected_count)
      fail(f, "has " + std::to_string(a.count) + " elements but POSITION has " +
                  std::to_string(expected_count));
    return a;
  }

  void read_mesh(Instance& inst, std::vector<std::vector<Influence>>& influences, size_t& unnormalized) {
    const auto& mesh = model.meshes[size_t(inst.mesh)];
    const Skin& skin = ch.skins[size_t(inst.skin)];
    const std::string mf = idx("meshes", size_t(inst.mesh));
    if (mesh.primitives.empty()) fail(mf + ".primitives", "the mesh has no primitives");
    const size_t target_count = mesh.primitives[0].targets.size();
    inst.morph_target_count = int(target_count);
    // Deltas are filled per primitive into a per-target list, then laid out densely.
    std::vector<std::vector<double>> deltas(target_count);

    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const auto& prim = mesh.primitives[p];
      const std::string pf = mf + "." + idx("primitives", p);
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        static const char* names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
        fail(pf + ".mode", "mode " + std::to_string(mode) +
                               (mode >= 0 && mode < 4 ? std::string(" (") + names[mode] + ")" : "") +
                               " is not supported: volskin needs triangles (4, 5 or 6)");
      }
      if (!prim.attributes.count("POSITION")) fail(pf + ".attributes", "has no POSITION");
      const AccessorData pos = attribute(prim, "POSITION", pf, 0);
      if (pos.components != 3) fail(pf + ".attributes.POSITION", "must be VEC3");
      const size_t n = pos.count;
      // A mesh instanced by many nodes multiplies its vertices: bound the total.
      if (size_t(ch.vertex_count()) + n > kMaxVertices)
        fail(pf + ".attributes.POSITION", "the character would have more than " + std::to_string(kMaxVertices) +
                                              " vertices (skinned nodes x their meshes' vertices)");
      const uint32_t base = ch.vertex_count();

      PrimitiveRange range;
      range.instance = int(ch.instances.size());
      range.mesh = inst.mesh;
      range.primitive = int(p);
      range.first_vertex = base;
      range.vertex_count = uint32_t(n);
      range.first_triangle = ch.triangle_count();

      ch.rest_positions.insert(ch.rest_positions.end(), pos.values.begin(), pos.values.end());
      if (prim.attributes.count("NORMAL")) {
        const AccessorData nrm = attribute(prim, "NORMAL", pf, n);
        if (nrm.components != 3) fail(pf + ".attributes.NORMAL", "must be VEC3");
        ch.rest_normals.insert(ch.rest_normals.end(), nrm.values.begin(), nrm.values.end());
        ch.has_normal.insert(ch.has_normal.end(), n, 1);
      } else {
        ch.rest_normals.insert(ch.rest_normals.end(), n * 3, 0.0);
        ch.has_normal.insert(ch.has_normal.end(), n, 0);
      }
      if (prim.attributes.count("TEXCOORD_0")) {
        const AccessorData uv = attribute(prim, "TEXCOORD_0", pf, n);
        if (uv.components != 2) fail(pf + ".attributes.TEXCOORD_0", "must be VEC2");
        for (double x : uv.values) ch.uvs.push_back(float(x));
        ch.has_uv.insert(ch.has_uv.end(), n, 1);
        range.has_uv = true;
      } else {
        ch.uvs.insert(ch.uvs.end(), n * 2, 0.0f);
        ch.has_uv.insert(ch.has_uv.end(), n, 0);
      }

      read_influences(prim, pf, n, skin, influences, unnormalized);
      read_triangles(prim, pf, mode, n, base);

      const size_t mesh_vertices = size_t(ch.vertex_count()) - inst.first_vertex;  // this primitive included
      if (target_count && target_count * mesh_vertices * 3 > kMaxAccessorElements)
        fail(pf + ".targets", std::to_string(target_count) + " morph targets of " + std::to_string(mesh_vertices) +
                                  " vertices are beyond the supported size");
      if (prim.targets.size() != target_count)
        fail(pf + ".targets", "has " + std::to_string(prim.targets.size()) +
                                  " morph targets but primitive 0 has " + std::to_string(target_count));
      for (size_t t = 0; t < target_count; ++t) {
        const auto& target = prim.targets[t];
        auto it = target.find("POSITION");
        if (it == target.end()) {
          deltas[t].insert(deltas[t].end(), n * 3, 0.0);
          continue;
        }
        const std::string tf = pf + "." + idx("targets", t) + ".POSITION";
        const AccessorData d = read_accessor(model, it->second, file, tf);
        if (d.components != 3 || d.count != n)
          fail(tf, "must be VEC3 with " + std::to_string(n) + " elements (has " +
                       std::to_string(d.count) + ")");
        deltas[t].insert(deltas[t].end(), d.values.begin(), d.values.end());
      }

      range.triangle_count = ch.triangle_count() - range.first_triangle;
      ch.primitives.push_back(range);
    }

    for (const auto& d : deltas) inst.morph_deltas.insert(inst.morph_deltas.end(), d.begin(), d.end());
    const Node& node = ch.nodes[size_t(inst.node)];
    const auto& nw = model.nodes[size_t(inst.node)].weights;
    const std::vector<double>& w = !nw.empty() ? nw : mesh.weights;
    inst.default_weights.assign(target_count, 0.0);
    if (!w.empty()) {
      if (w.size() != target_count || !all_finite(w))
        fail(!nw.empty() ? idx("nodes", size_t(inst.node)) + ".weights" : mf + ".weights",
             "must have " + std::to_string(target_count) + " finite numbers (one per morph target)");
      inst.default_weights = w;
    }
    (void)node;
  }

  void read_influences(const tinygltf::Primitive& prim, const std::string& pf, size_t n,
                       const Skin& skin, std::vector<std::vector<Influence>>& influences,
                       size_t& unnormalized) {
    const size_t first = influences.size();
    influences.resize(first + n);
    int sets = 0;
    for (int s = 0;; ++s) {
      const std::string jn = "JOINTS_" + std::to_string(s), wn = "WEIGHTS_" + std::to_string(s);
      const bool hj = prim.attributes.count(jn) > 0, hw = prim.attributes.count(wn) > 0;
      if (!hj && !hw) break;
      if (hj != hw) fail(pf + ".attributes", "has " + (hj ? jn : wn) + " without " + (hj ? wn : jn));
      ++sets;
      const AccessorData j = attribute(prim, jn, pf, n);
      const AccessorData w = attribute(prim, wn, pf, n);
      if (j.components != 4 || (j.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                 j.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) || j.normalized)
        fail(pf + ".attributes." + jn, "must be VEC4 unsigned byte or unsigned short");
      if (w.components != 4 ||
          !(w.component_type == TINYGLTF_COMPONENT_TYPE_FLOAT ||
            ((w.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
              w.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) && w.normalized)))
        fail(pf + ".attributes." + wn, "must be VEC4 float or normalized unsigned byte/short");
      for (size_t v = 0; v < n; ++v)
        for (int k = 0; k < 4; ++k) {
          const double weight = w.values[v * 4 + size_t(k)];
          const double joint = j.values[v * 4 + size_t(k)];
          if (weight < 0)
            fail(pf + ".attributes." + wn, "vertex " + std::to_string(v) + " has a negative weight");
          if (weight == 0) continue;
          if (joint >= double(skin.joints.size()))
            fail(pf + ".attributes." + jn,
                 "vertex " + std::to_string(v) + " uses joint " + std::to_string(size_t(joint)) +
                     " but the skin has " + std::to_string(skin.joints.size()) + " joints");
          const uint32_t flat = uint32_t(skin.joint_offset) + uint32_t(joint);
          auto& list = influences[first + v];
          auto it = std::find_if(list.begin(), list.end(), [&](const Influence& e) { return e.joint == flat; });
          if (it != list.end()) it->weight += weight;
          else list.push_back({flat, weight});
        }
    }
    if (!sets) fail(pf + ".attributes", "has no JOINTS_0/WEIGHTS_0: a skinned mesh needs skin weights");
    for (size_t v = 0; v < n; ++v) {
      auto& list = influences[first + v];
      double sum = 0;
      for (const auto& e : list) sum += e.weight;
      if (!(sum > 0))
        fail(pf + ".attributes.WEIGHTS_0", "vertex " + std::to_string(v) + " has all-zero skin weights");
      // Tolerance covers 8-bit quantisation of weights that were meant to sum to 1.
      if (std::abs(sum - 1) > 2.0 / 255.0) ++unnormalized;
      for (auto& e : list) e.weight /= sum;
      // Canonical order: seam duplicates with equal influences skin bit-identically.
      std::sort(list.begin(), list.end(), [](const Influence& a, const Influence& b) { return a.joint < b.joint; });
    }
  }

  void read_triangles(const tinygltf::Primitive& prim, const std::string& pf, int mode, size_t n,
                      uint32_t base) {
    std::vector<uint32_t> order;
    if (prim.indices >= 0) {
      const AccessorData ind = read_accessor(model, prim.indices, file, pf + ".indices");
      if (ind.components != 1 || (ind.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                  ind.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                  ind.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
          ind.normalized)
        fail(pf + ".indices", "must be a SCALAR unsigned byte, short or int accessor");
      order.resize(ind.count);
      for (size_t i = 0; i < ind.count; ++i) {
        if (ind.values[i] >= double(n))
          fail(pf + ".indices", "index " + std::to_string(size_t(ind.values[i])) + " at position " +
                                    std::to_string(i) + " is out of range (" + std::to_string(n) +
                                    " vertices)");
        order[i] = uint32_t(ind.values[i]);
      }
    } else {
      order.resize(n);
      for (size_t i = 0; i < n; ++i) order[i] = uint32_t(i);
    }
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
      ch.triangles.push_back(base + a);
      ch.triangles.push_back(base + b);
      ch.triangles.push_back(base + c);
    };
    const std::string what = prim.indices >= 0 ? pf + ".indices" : pf + ".attributes.POSITION";
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (order.size() % 3)
        fail(what, std::to_string(order.size()) + " vertices is not a multiple of 3 for TRIANGLES");
      for (size_t i = 0; i + 2 < order.size(); i += 3) emit(order[i], order[i + 1], order[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (size_t i = 0; i + 2 < order.size(); ++i)
        if (i % 2 == 0) emit(order[i], order[i + 1], order[i + 2]);
        else emit(order[i + 1], order[i], order[i + 2]);
    } else {
      for (size_t i = 1; i + 1 < order.size(); ++i) emit(order[0], order[i], order[i + 1]);
    }
  }

  void read_animations() {
    for (size_t a = 0; a < model.animations.size(); ++a) {
      const auto& src = model.animations[a];
      const std::string af = idx("animations", a);
      Clip clip;
      clip.name = src.name;
      bool any = false;
      for (size_t c = 0; c < src.channels.size(); ++c) {
        const auto& chn = src.channels[c];
        const std::string cf = af + "." + idx("channels", c);
        if (chn.target_node < 0) continue;  // targets defined by extensions: not ours
        if (size_t(chn.target_node) >= ch.nodes.size())
          fail(cf + ".target.node", "node " + std::to_string(chn.target_node) + " does not exist (" +
                                        std::to_string(ch.nodes.size()) + " nodes)");
        Channel out;
        out.node = chn.target_node;
        const Node& node = ch.nodes[size_t(out.node)];
        if (chn.target_path == "translation") out.path = ChannelPath::Translation, out.width = 3;
        else if (chn.target_path == "rotation") out.path = ChannelPath::Rotation, out.width = 4;
        else if (chn.target_path == "scale") out.path = ChannelPath::Scale, out.width = 3;
        else if (chn.target_path == "weights") {
          out.path = ChannelPath::Weights;
          const int mesh = node.mesh;
          const size_t targets = mesh >= 0 ? model.meshes[size_t(mesh)].primitives.empty()
                                                 ? 0
                                                 : model.meshes[size_t(mesh)].primitives[0].targets.size()
                                           : 0;
          if (targets == 0)
            fail(cf + ".target", "animates weights of node " + std::to_string(out.node) +
                                     ", which has no morph targets");
          out.width = int(targets);
        } else {
          ch.warnings.push_back(cf + ".target.path: '" + chn.target_path + "' is not supported; channel ignored");
          continue;
        }
        if (node.has_matrix && out.path != ChannelPath::Weights)
          fail(cf + ".target.node", "node " + std::to_string(out.node) +
                                        " is given by a matrix and cannot be animated (glTF 2.0 §3.5.3)");
        if (chn.sampler < 0 || size_t(chn.sampler) >= src.samplers.size())
          fail(cf + ".sampler", "sampler " + std::to_string(chn.sampler) + " does not exist (" +
                                    std::to_string(src.samplers.size()) + " samplers)");
        const auto& smp = src.samplers[size_t(chn.sampler)];
        const std::string sf = af + "." + idx("samplers", size_t(chn.sampler));
        if (smp.interpolation.empty() || smp.interpolation == "LINEAR") out.interpolation = Interpolation::Linear;
        else if (smp.interpolation == "STEP") out.interpolation = Interpolation::Step;
        else if (smp.interpolation == "CUBICSPLINE") out.interpolation = Interpolation::CubicSpline;
        else fail(sf + ".interpolation", "'" + smp.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");

        const AccessorData in = read_accessor(model, smp.input, file, sf + ".input");
        if (in.components != 1 || in.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT)
          fail(sf + ".input", "must be a SCALAR float accessor");
        for (size_t k = 1; k < in.count; ++k)
          if (!(in.values[k] > in.values[k - 1]))
            fail(sf + ".input", "key times must strictly increase: key " + std::to_string(k) + " (" +
                                    std::to_string(in.values[k]) + " s) is not after key " +
                                    std::to_string(k - 1) + " (" + std::to_string(in.values[k - 1]) + " s)");
        if (out.interpolation == Interpolation::CubicSpline && in.count < 2)
          fail(sf + ".input", "CUBICSPLINE needs at least 2 keys");
        const AccessorData val = read_accessor(model, smp.output, file, sf + ".output");
        const size_t per_key = out.interpolation == Interpolation::CubicSpline ? 3 : 1;
        const size_t expected = in.count * per_key * size_t(out.width);
        const bool type_ok = out.path == ChannelPath::Weights ? val.components == 1
                                                              : val.components == out.width;
        if (!type_ok)
          fail(sf + ".output", std::string("must be ") +
                                   (out.path == ChannelPath::Weights ? "SCALAR" : out.width == 4 ? "VEC4" : "VEC3") +
                                   " for a " + chn.target_path + " channel");
        if (val.values.size() != expected)
          fail(sf + ".output", "has " + std::to_string(val.values.size() / size_t(val.components)) +
                                   " elements; " + std::to_string(in.count) + " keys need " +
                                   std::to_string(expected / size_t(val.components)));
        out.times = in.values;
        out.values = val.values;
        if (!any) clip.start = out.times.front(), clip.end = out.times.back();
        clip.start = std::min(clip.start, out.times.front());
        clip.end = std::max(clip.end, out.times.back());
        any = true;
        clip.channels.push_back(std::move(out));
      }
      ch.clips.push_back(std::move(clip));
    }
  }
};

}  // namespace

void read_gltf_model(const std::string& path, tinygltf::Model& model) {
  read_gltf_model_from_memory(read_file(path), path, model);
}

void read_gltf_model_from_memory(const std::string& bytes, const std::string& path, tinygltf::Model& model) {
  if (bytes.size() > size_t(UINT32_MAX)) throw InputError(path, "", "files over 4 GiB are not supported");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  std::string json = bytes;
  if (binary) {
    check_glb_container(path, bytes);
    uint32_t json_length;
    std::memcpy(&json_length, bytes.data() + 12, 4);
    json = bytes.substr(20, json_length);
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  std::string err, warn;
  const std::string base = std::filesystem::path(path).parent_path().string();
  const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                       unsigned(bytes.size()), base)
                         : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
  if (!ok) {
    explain_load_failure(path, json);
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(path, "", "cannot parse glTF: " + (err.empty() ? std::string("unknown error") : err));
  }
}

Character character_from_model(const tinygltf::Model& model, const std::string& path) {
  Reader r{model, path, {}, {}};
  r.ch.source = path;
  for (size_t i = 0; i < model.extensionsRequired.size(); ++i)
    if (!extension_is_harmless(model.extensionsRequired[i]))
      r.fail(idx("extensionsRequired", i), "required extension '" + model.extensionsRequired[i] +
                                               "' is not supported");
  for (const auto& m : model.meshes) r.ch.mesh_names.push_back(m.name);
  r.read_nodes();
  r.read_skins();
  r.read_instances();
  r.read_animations();
  return std::move(r.ch);
}

Character load_character_from_memory(const std::string& bytes, const std::string& path) {
  tinygltf::Model model;
  read_gltf_model_from_memory(bytes, path, model);
  return character_from_model(model, path);
}

Character load_character(const std::string& path) {
  tinygltf::Model model;
  read_gltf_model(path, model);
  return character_from_model(model, path);
}

}  // namespace volskin
