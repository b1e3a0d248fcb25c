// Building a Character from a parsed glTF model, with every range, count,
// index, number and matrix checked first (tinygltf checks little). One step per
// file: skeleton (nodes, skins), meshes (instances, attributes, influences,
// triangles, morph targets), animations.
#pragma once

#include <tiny_gltf.h>

#include <cstdint>
#include <string>
#include <vector>

#include "gltf/accessor.h"
#include "volskin/character.h"
#include "volskin/errors.h"
#include "volskin/gltf.h"

namespace volskin {

/// A mesh instanced by many nodes multiplies its vertices: the total is bounded.
constexpr size_t kMaxVertices = size_t(1) << 26;

struct CharacterBuilder {
  const tinygltf::Model& model;
  const std::string& file;
  Character ch;
  std::vector<int> node_instance;  // node -> instance index or -1
  std::vector<char> position_read;  // accessor -> read as a skinned primitive's POSITION

  struct Influence {
    uint32_t joint;
    double weight;
  };

  uint64_t max_vertices = UINT64_MAX;  // LoadLimits::max_vertices
  uint32_t max_instancing = UINT32_MAX;  // LoadLimits::max_instancing

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw InputError(file, field, problem);
  }

  // build_skeleton.cpp
  void read_nodes();
  void read_node_transform(size_t i);
  void link_children();
  void read_skins();
  void read_inverse_bind_matrices(size_t s, Skin& skin);
  std::vector<char> nodes_in_scene() const;

  // build_meshes.cpp
  void check_vertex_budget(const std::vector<char>& in_scene) const;
  void read_instances();
  AccessorData attribute(const tinygltf::Primitive& prim, const std::string& name, const std::string& pf,
                         size_t expected_count);
  void check_primitive_counts(const tinygltf::Primitive& prim, const std::string& pf);
  void read_mesh(Instance& inst, std::vector<std::vector<Influence>>& influences, size_t& unnormalized);
  int triangle_mode(const tinygltf::Primitive& prim, const std::string& pf);
  void read_default_weights(Instance& inst, const tinygltf::Mesh& mesh, const std::string& mf);
  void read_vertex_attributes(const tinygltf::Primitive& prim, const std::string& pf, const AccessorData& pos,
                              PrimitiveRange& range);
  void read_morph_targets(const tinygltf::Primitive& prim, const std::string& pf, size_t n, size_t first_vertex,
                          std::vector<std::vector<double>>& deltas);
  void read_influences(const tinygltf::Primitive& prim, const std::string& pf, size_t n, const Skin& skin,
                       std::vector<std::vector<Influence>>& influences, size_t& unnormalized);
  void read_triangles(const tinygltf::Primitive& prim, const std::string& pf, int mode, size_t n, uint32_t base);

  // build_animations.cpp
  void read_animations();
  bool read_channel(size_t a, size_t c, Channel& out);
  bool read_channel_target(const tinygltf::AnimationChannel& chn, const std::string& cf, Channel& out);
  void read_channel_keys(const tinygltf::AnimationSampler& smp, const std::string& sf, const std::string& target_path,
                         Channel& out);
};

/// True when all numbers are finite.
bool all_finite(const std::vector<double>& v);

}  // namespace volskin
