// glTF meshes of the skinned nodes: vertex attributes, skin influences,
// triangles (lists, strips, fans) and morph targets, in glTF order.
#include <algorithm>
#include <cmath>

#include "core/strings.h"
#include "gltf/character_builder.h"

namespace volskin {
namespace {

std::string idx(const char* array, size_t i) { return field_index(array, i); }

std::string quoted_name(const std::string& name) { return name.empty() ? "" : " '" + name + "'"; }

}  // namespace

// The vertices the skinned nodes would build, from the accessors' counts:
// refused before any is allocated (a 500 KB file can instance a mesh 4,095 times).
void CharacterBuilder::check_vertex_budget(const std::vector<char>& in_scene) const {
  uint64_t vertices = 0, held = 0;
  std::vector<char> counted(model.accessors.size(), 0);
  for (size_t i = 0; i < ch.nodes.size(); ++i) {
    const Node& node = ch.nodes[i];
    if (node.mesh < 0 || node.skin < 0 || !in_scene[i] || size_t(node.mesh) >= model.meshes.size()) continue;
    const auto& prims = model.meshes[size_t(node.mesh)].primitives;
    for (size_t p = 0; p < prims.size(); ++p) {
      const auto it = prims[p].attributes.find("POSITION");
      if (it == prims[p].attributes.end()) continue;  // read_mesh names what is wrong
      const std::string f = idx("meshes", size_t(node.mesh)) + "." + idx("primitives", p) + ".attributes.POSITION";
      const AccessorShape pos = accessor_shape(model, it->second, file, f);
      vertices += std::min(pos.count, pos.held);  // positions it does not hold: read_mesh's message
      if (!counted[size_t(it->second)]) held += std::min(pos.count, pos.held);
      counted[size_t(it->second)] = 1;
    }
  }
  if (vertices > kInstancingFloor && double(vertices) > double(max_instancing) * double(held))
    throw LimitError(file, "nodes", "max_instancing",
                     "its skinned nodes instance the " + std::to_string(held) + " vertices the file holds " +
                         std::to_string(vertices / std::max<uint64_t>(held, 1)) + " times over (" +
                         std::to_string(vertices) + " vertices), more than the limit of " +
                         std::to_string(max_instancing) + " beyond " + std::to_string(kInstancingFloor) + " vertices");
  if (vertices > max_vertices)
    throw LimitError(file, "nodes", "max_vertices",
                     "its skinned nodes hold " + std::to_string(vertices) + " vertices in all (a mesh counts once per "
                     "node that skins it), more than the limit of " + std::to_string(max_vertices));
}

void CharacterBuilder::read_instances() {
  const std::vector<char> in_scene = nodes_in_scene();
  check_vertex_budget(in_scene);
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
  for (size_t a = 0; a < position_read.size(); ++a)
    if (position_read[a]) ch.file_vertex_count += uint32_t(model.accessors[a].count);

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

AccessorData CharacterBuilder::attribute(const tinygltf::Primitive& prim, const std::string& name,
                       const std::string& pf, size_t expected_count) {
  const std::string f = pf + ".attributes." + name;
  AccessorData a = read_accessor(model, prim.attributes.at(name), file, f);
  if (expected_count && a.count != expected_count)
    fail(f, "has " + std::to_string(a.count) + " elements but POSITION has " +
                std::to_string(expected_count));
  return a;
}

// Every count of a primitive, from the accessors' metadata, before anything is
// expanded: a 2 KB file may declare 2^25 elements that it does not hold.
void CharacterBuilder::check_primitive_counts(const tinygltf::Primitive& prim, const std::string& pf) {
  const std::string posf = pf + ".attributes.POSITION";
  const int pi = prim.attributes.at("POSITION");
  const AccessorShape pos = accessor_shape(model, pi, file, posf);
  if (pos.held < pos.count)
    fail(posf, "accessors[" + std::to_string(pi) + "] has no bufferView: the file holds " + std::to_string(pos.held) +
                   " of its " + std::to_string(pos.count) + " positions (the rest would all be at the origin)");
  for (const auto& [name, index] : prim.attributes) {
    const AccessorShape a = accessor_shape(model, index, file, pf + ".attributes." + name);
    if (a.count != pos.count)
      fail(pf + ".attributes." + name, "has " + std::to_string(a.count) + " elements but POSITION has " +
                                           std::to_string(pos.count));
  }
  for (size_t t = 0; t < prim.targets.size(); ++t)
    for (const auto& [name, index] : prim.targets[t]) {
      const std::string tf = pf + "." + idx("targets", t) + "." + name;
      const AccessorShape a = accessor_shape(model, index, file, tf);
      if (a.count != pos.count)
        fail(tf, "must be VEC3 with " + std::to_string(pos.count) + " elements (has " + std::to_string(a.count) + ")");
    }
}

// The primitive's mode: triangles, a strip or a fan (fails on points and lines).
int CharacterBuilder::triangle_mode(const tinygltf::Primitive& prim, const std::string& pf) {
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    static const char* names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    fail(pf + ".mode", "mode " + std::to_string(mode) +
                           (mode >= 0 && mode < 4 ? std::string(" (") + names[mode] + ")" : "") +
                           " is not supported: volskin needs triangles (4, 5 or 6)");
  }
  return mode;
}

// The instance's morph weights: its node's, else its mesh's, else all 0.
void CharacterBuilder::read_default_weights(Instance& inst, const tinygltf::Mesh& mesh, const std::string& mf) {
  const size_t target_count = size_t(inst.morph_target_count);
  const auto& nw = model.nodes[size_t(inst.node)].weights;
  const std::vector<double>& w = !nw.empty() ? nw : mesh.weights;
  inst.default_weights.assign(target_count, 0.0);
  if (!w.empty()) {
    if (w.size() != target_count || !all_finite(w))
      fail(!nw.empty() ? idx("nodes", size_t(inst.node)) + ".weights" : mf + ".weights",
           "must have " + std::to_string(target_count) + " finite numbers (one per morph target)");
    inst.default_weights = w;
  }
}

void CharacterBuilder::read_mesh(Instance& inst, std::vector<std::vector<Influence>>& influences, size_t& unnormalized) {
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
    const int mode = triangle_mode(prim, pf);
    if (!prim.attributes.count("POSITION")) fail(pf + ".attributes", "has no POSITION");
    check_primitive_counts(prim, pf);
    position_read.resize(model.accessors.size(), 0);
    position_read[size_t(prim.attributes.at("POSITION"))] = 1;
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

    read_vertex_attributes(prim, pf, pos, range);
    read_influences(prim, pf, n, skin, influences, unnormalized);
    read_triangles(prim, pf, mode, n, base);
    read_morph_targets(prim, pf, n, inst.first_vertex, deltas);

    range.triangle_count = ch.triangle_count() - range.first_triangle;
    ch.primitives.push_back(range);
  }

  for (const auto& d : deltas) inst.morph_deltas.insert(inst.morph_deltas.end(), d.begin(), d.end());
  read_default_weights(inst, mesh, mf);
}

void CharacterBuilder::read_vertex_attributes(const tinygltf::Primitive& prim, const std::string& pf,
                                              const AccessorData& pos, PrimitiveRange& range) {
  const size_t n = pos.count;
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
}

void CharacterBuilder::read_morph_targets(const tinygltf::Primitive& prim, const std::string& pf, size_t n,
                                          size_t first_vertex, std::vector<std::vector<double>>& deltas) {
  const size_t target_count = deltas.size();
  const size_t mesh_vertices = size_t(ch.vertex_count()) - first_vertex;  // this primitive included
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
}

void CharacterBuilder::read_influences(const tinygltf::Primitive& prim, const std::string& pf, size_t n,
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

void CharacterBuilder::read_triangles(const tinygltf::Primitive& prim, const std::string& pf, int mode, size_t n,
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

}  // namespace volskin
