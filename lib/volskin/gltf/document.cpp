#include "gltf/document.h"

#include "gltf/model.h"

namespace volskin {

GltfDocument::GltfDocument() : impl_(std::make_unique<Impl>()) {}
GltfDocument::~GltfDocument() = default;

int GltfDocument::primitive_material(int mesh, int primitive) const {
  const tinygltf::Model& m = impl_->model;
  const int material = m.meshes[size_t(mesh)].primitives[size_t(primitive)].material;
  return material >= 0 && size_t(material) < m.materials.size() ? material : -1;
}

size_t GltfDocument::material_count() const { return impl_->model.materials.size(); }

MaterialFacts GltfDocument::material(int index) const {
  const tinygltf::Model& m = impl_->model;
  const tinygltf::Material& material = m.materials.at(size_t(index));
  const tinygltf::PbrMetallicRoughness& pbr = material.pbrMetallicRoughness;
  MaterialFacts f;
  f.name = material.name;
  f.base_color = pbr.baseColorFactor;
  const int t = pbr.baseColorTexture.index;
  f.has_base_texture = t >= 0;
  const int image = t >= 0 && size_t(t) < m.textures.size() ? m.textures[size_t(t)].source : -1;
  f.base_image = image >= 0 && size_t(image) < m.images.size() ? image : -1;
  return f;
}

size_t GltfDocument::texture_count() const { return impl_->model.textures.size(); }
size_t GltfDocument::sampler_count() const { return impl_->model.samplers.size(); }
size_t GltfDocument::image_count() const { return impl_->model.images.size(); }
size_t GltfDocument::skin_count() const { return impl_->model.skins.size(); }
size_t GltfDocument::animation_count() const { return impl_->model.animations.size(); }
const std::string& GltfDocument::copyright() const { return impl_->model.asset.copyright; }
const std::vector<std::string>& GltfDocument::extensions_required() const { return impl_->model.extensionsRequired; }

std::vector<std::string> GltfDocument::buffer_uris() const {
  std::vector<std::string> uris;
  for (const auto& b : impl_->model.buffers) uris.push_back(b.uri);
  return uris;
}

std::vector<std::string> GltfDocument::image_uris() const {
  std::vector<std::string> uris;
  for (const auto& i : impl_->model.images) uris.push_back(i.uri);
  return uris;
}

size_t GltfDocument::mesh_count() const { return impl_->model.meshes.size(); }
size_t GltfDocument::node_count() const { return impl_->model.nodes.size(); }
int GltfDocument::node_mesh(size_t node) const { return impl_->model.nodes[node].mesh; }
bool GltfDocument::image_in_buffer_view(size_t image) const { return impl_->model.images[image].bufferView >= 0; }
size_t GltfDocument::channel_count(int anim) const { return impl_->model.animations[size_t(anim)].channels.size(); }

ChannelFacts GltfDocument::channel(int anim, size_t c) const {
  return channel_facts(impl_->model.animations[size_t(anim)].channels[c]);
}

SamplerFacts GltfDocument::sampler(int anim, int s) const {
  return sampler_facts(impl_->model.animations[size_t(anim)].samplers[size_t(s)]);
}

const std::string& GltfDocument::generator() const { return impl_->model.asset.generator; }
size_t GltfDocument::buffer_count() const { return impl_->model.buffers.size(); }
const std::vector<unsigned char>& GltfDocument::buffer_data(size_t buffer) const {
  return impl_->model.buffers[buffer].data;
}

ChannelFacts channel_facts(const tinygltf::AnimationChannel& c) { return {c.sampler, c.target_node, c.target_path}; }
SamplerFacts sampler_facts(const tinygltf::AnimationSampler& s) { return {s.input, s.output, s.interpolation}; }

uint64_t GltfDocument::buffer_bytes() const {
  uint64_t n = 0;
  for (const auto& b : impl_->model.buffers) n += b.data.size();
  return n;
}

}  // namespace volskin
