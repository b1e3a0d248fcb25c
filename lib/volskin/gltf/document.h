// The parsed input file, kept for the writers that carry it over (glb frames
// take its materials and images, the rig output all of it). A Character built
// by load_character() holds one (Character::document).
//
// The seam: outside gltf/ the document is opaque. Readers ask it the facts
// below in volskin's own types; writers that edit or build glTF go through
// gltf/document_edit.h, gltf/appearance.h and gltf/static_mesh.h. The parser's
// model lives in gltf/model.h, which only gltf/ (and tests) include.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace volskin {

/// What the OBJ writer carries over from a material (base colour only).
struct MaterialFacts {
  std::string name;
  std::vector<double> base_color;  // baseColorFactor as parsed (RGBA, 1 1 1 1 when absent)
  bool has_base_texture = false;   // baseColorTexture given
  int base_image = -1;             // the image its texture samples, -1 when the texture or its source does not exist
};

/// An animation channel and sampler as the writers see them.
struct ChannelFacts {
  int sampler = -1, node = -1;
  std::string path;  // "translation", "rotation", "scale", "weights"
};
struct SamplerFacts {
  int input = -1, output = -1;  // accessors
  std::string interpolation;    // "LINEAR", "STEP", "CUBICSPLINE"
};

class GltfDocument {
public:
  GltfDocument();
  ~GltfDocument();
  GltfDocument(const GltfDocument&) = delete;
  GltfDocument& operator=(const GltfDocument&) = delete;

  std::string path;  // as given: names the file in messages, locates external images

  /// The material of mesh `mesh`'s primitive `primitive`: -1 when it has none
  /// or names one that does not exist. The indices must exist.
  int primitive_material(int mesh, int primitive) const;
  size_t material_count() const;
  MaterialFacts material(int index) const;
  size_t texture_count() const;
  size_t sampler_count() const;
  size_t image_count() const;
  size_t skin_count() const;
  size_t animation_count() const;
  const std::string& copyright() const;
  const std::vector<std::string>& extensions_required() const;
  size_t mesh_count() const;
  size_t node_count() const;
  int node_mesh(size_t node) const;
  bool image_in_buffer_view(size_t image) const;
  size_t channel_count(int anim) const;
  ChannelFacts channel(int anim, size_t c) const;
  SamplerFacts sampler(int anim, int s) const;
  const std::string& generator() const;
  size_t buffer_count() const;
  const std::vector<unsigned char>& buffer_data(size_t buffer) const;
  /// The uris of the buffers and images (files beside the input, data: URIs; "" for none).
  std::vector<std::string> buffer_uris() const;
  std::vector<std::string> image_uris() const;
  /// Bytes of all buffers as loaded.
  uint64_t buffer_bytes() const;

  struct Impl;  // gltf/model.h
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace volskin
