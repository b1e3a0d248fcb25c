// The seam for writers that edit glTF: a copy of an input document that the
// rig output adds to (accessors, morph targets, animation samplers and
// channels, nodes), then serialises as a .glb over a BIN chunk the writer laid
// out. What to add is the writer's (formats/rig); how it is stored in the
// parser's model and serialised is here, in volskin's own types. Indices are
// glTF's; the caller passes ones that exist.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "gltf/document.h"

namespace volskin {

/// A new accessor: `width` 1, 3 or 4 floats (SCALAR, VEC3, VEC4) per element.
/// Its bufferView (and those of a sparse block) are set later (set_view).
struct AccessorSpec {
  int width = 1;
  size_t count = 0;
  size_t byte_offset = 0;
  std::vector<double> min, max;  // empty: none
  // A sparse accessor (count listed elements, the rest zero): the glTF
  // componentType of its indices and where indices and values start.
  size_t sparse_count = 0;
  int sparse_index_type = 0;
  size_t sparse_indices_offset = 0, sparse_values_offset = 0;
};

/// A new node: its name, rotation (x, y, z, w; empty: none), scale (empty: none) and children.
struct NodeSpec {
  std::string name;
  std::vector<double> rotation, scale;
  std::vector<int> children;
};

class DocumentEdit {
public:
  /// A copy of `input` without its buffers; `input` must outlive the edit.
  explicit DocumentEdit(const GltfDocument& input);
  ~DocumentEdit();
  const GltfDocument& input() const { return input_; }

  // Buffers, views and accessors.
  enum class ViewRole { View, SparseIndices, SparseValues };
  int add_buffer_view(size_t offset, size_t length, int target, int stride);
  /// Adds `base[b]` to the offset of every view of input buffer b, now buffer 0.
  void rebase_buffer_views(const std::vector<size_t>& base);
  int add_accessor(const AccessorSpec& spec);
  void set_view(int accessor, ViewRole role, int view);

  // Images.
  void set_image_uri(size_t image, const std::string& uri);
  void embed_image(size_t image, int view, const std::string& mime_type);

  // Meshes, primitives, nodes.
  size_t mesh_count() const;
  size_t node_count() const;
  int node_mesh(size_t node) const;
  void set_node_mesh(size_t node, int mesh);
  /// Appends a copy of input mesh `mesh`; returns its index.
  int copy_input_mesh(size_t mesh);
  /// Accessor of a primitive attribute, -1 when it has none.
  int attribute(int mesh, int primitive, const std::string& name) const;
  void set_attribute(int mesh, int primitive, const std::string& name, int accessor);
  void add_position_target(int mesh, int primitive, int accessor);
  /// Default morph weights: resized (zeros appended) only where the file gives some.
  void extend_mesh_weights(int mesh, size_t count);
  void extend_node_weights(int node, size_t count);
  void set_node_weights(int node, const std::vector<double>& weights);
  int add_node(const NodeSpec& node);
  size_t scene_count() const;
  std::vector<int> scene_nodes(size_t scene) const;
  void set_scene_nodes(size_t scene, const std::vector<int>& nodes);

  // Animations.
  size_t animation_count() const;
  int add_animation(const std::string& name);
  /// Keeps only these animations, in this order.
  void keep_animations(const std::vector<int>& order);
  size_t channel_count(int anim) const;
  ChannelFacts channel(int anim, size_t c) const;
  SamplerFacts sampler(int anim, int s) const;
  /// Channels of `anim` whose sampler is `s`.
  size_t sampler_users(int anim, int s) const;
  /// A fresh sampler replacing sampler `s` (keeping its extras).
  void replace_sampler(int anim, int s, const SamplerFacts& with);
  int add_sampler(int anim, const SamplerFacts& smp);
  /// A copy of sampler `s` with another output accessor; returns its index.
  int copy_sampler(int anim, int s, int output);
  void set_sampler_output(int anim, int s, int output);
  void set_channel_sampler(int anim, size_t c, int s);
  void add_channel(int anim, int sampler, int node, const std::string& path);

  /// The .glb: one buffer holding `bin` (named as the input's first buffer,
  /// with its extras), asset.generator `generator`. Images without a
  /// bufferView keep their uri (nothing is encoded). Throws OutputError when
  /// the model cannot be serialised.
  std::string write_glb(const std::string& bin, const std::string& generator);

  struct Impl;  // gltf/-private (document_edit.cpp, json_view.cpp)
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

private:
  const GltfDocument& input_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volskin
