#include "gltf/document_edit.h"

#include <algorithm>
#include <sstream>

#include "gltf/model.h"
#include "volskin/errors.h"

namespace volskin {

namespace {

int edit_accessor_type(int width) {
  return width == 1 ? TINYGLTF_TYPE_SCALAR : width == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
}

tinygltf::Primitive& edit_primitive(tinygltf::Model& m, int mesh, int primitive) {
  return m.meshes[size_t(mesh)].primitives[size_t(primitive)];
}

// Leaves images without a bufferView with their uri instead of encoding
// pixels (there are none: volskin never decodes images).
bool keep_image_uri(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) {
  return false;
}

}  // namespace

DocumentEdit::DocumentEdit(const GltfDocument& input) : input_(input), impl_(std::make_unique<Impl>()) {
  impl_->m = model_of(input);
  impl_->m.buffers.clear();
}

DocumentEdit::~DocumentEdit() = default;

int DocumentEdit::add_buffer_view(size_t offset, size_t length, int target, int stride) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = length;
  view.target = target;
  view.byteStride = size_t(stride);
  impl_->m.bufferViews.push_back(view);
  return int(impl_->m.bufferViews.size()) - 1;
}

void DocumentEdit::rebase_buffer_views(const std::vector<size_t>& base) {
  for (auto& view : impl_->m.bufferViews)
    if (view.buffer >= 0 && size_t(view.buffer) < base.size()) {
      view.byteOffset += base[size_t(view.buffer)];
      view.buffer = 0;
    }
}

int DocumentEdit::add_accessor(const AccessorSpec& spec) {
  tinygltf::Accessor a;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = edit_accessor_type(spec.width);
  a.count = spec.count;
  a.byteOffset = spec.byte_offset;
  a.minValues = spec.min;
  a.maxValues = spec.max;
  if (spec.sparse_count) {
    a.sparse.isSparse = true;
    a.sparse.count = int(spec.sparse_count);
    a.sparse.indices.componentType = spec.sparse_index_type;
    a.sparse.indices.byteOffset = int(spec.sparse_indices_offset);
    a.sparse.values.byteOffset = int(spec.sparse_values_offset);
  }
  impl_->m.accessors.push_back(std::move(a));
  return int(impl_->m.accessors.size()) - 1;
}

void DocumentEdit::set_view(int accessor, ViewRole role, int view) {
  tinygltf::Accessor& a = impl_->m.accessors[size_t(accessor)];
  if (role == ViewRole::View)
    a.bufferView = view;
  else if (role == ViewRole::SparseIndices)
    a.sparse.indices.bufferView = view;
  else
    a.sparse.values.bufferView = view;
}

void DocumentEdit::set_image_uri(size_t image, const std::string& uri) { impl_->m.images[image].uri = uri; }

void DocumentEdit::embed_image(size_t image, int view, const std::string& mime_type) {
  tinygltf::Image& i = impl_->m.images[image];
  i.bufferView = view;
  i.uri.clear();
  i.mimeType = mime_type;
}

size_t DocumentEdit::mesh_count() const { return impl_->m.meshes.size(); }
size_t DocumentEdit::node_count() const { return impl_->m.nodes.size(); }
int DocumentEdit::node_mesh(size_t node) const { return impl_->m.nodes[node].mesh; }
void DocumentEdit::set_node_mesh(size_t node, int mesh) { impl_->m.nodes[node].mesh = mesh; }

int DocumentEdit::copy_input_mesh(size_t mesh) {
  impl_->m.meshes.push_back(model_of(input_).meshes[mesh]);
  return int(impl_->m.meshes.size()) - 1;
}

int DocumentEdit::attribute(int mesh, int primitive, const std::string& name) const {
  const auto& attributes = impl_->m.meshes[size_t(mesh)].primitives[size_t(primitive)].attributes;
  const auto it = attributes.find(name);
  return it == attributes.end() ? -1 : it->second;
}

void DocumentEdit::set_attribute(int mesh, int primitive, const std::string& name, int accessor) {
  edit_primitive(impl_->m, mesh, primitive).attributes[name] = accessor;
}

void DocumentEdit::add_position_target(int mesh, int primitive, int accessor) {
  edit_primitive(impl_->m, mesh, primitive).targets.push_back({{"POSITION", accessor}});
}

void DocumentEdit::extend_mesh_weights(int mesh, size_t count) {
  std::vector<double>& w = impl_->m.meshes[size_t(mesh)].weights;
  if (!w.empty()) w.resize(count, 0.0);
}

void DocumentEdit::extend_node_weights(int node, size_t count) {
  std::vector<double>& w = impl_->m.nodes[size_t(node)].weights;
  if (!w.empty()) w.resize(count, 0.0);
}

void DocumentEdit::set_node_weights(int node, const std::vector<double>& weights) {
  impl_->m.nodes[size_t(node)].weights = weights;
}

int DocumentEdit::add_node(const NodeSpec& spec) {
  tinygltf::Node node;
  node.name = spec.name;
  node.rotation = spec.rotation;
  node.scale = spec.scale;
  node.children = spec.children;
  impl_->m.nodes.push_back(std::move(node));
  return int(impl_->m.nodes.size()) - 1;
}

size_t DocumentEdit::scene_count() const { return impl_->m.scenes.size(); }
std::vector<int> DocumentEdit::scene_nodes(size_t scene) const { return impl_->m.scenes[scene].nodes; }
void DocumentEdit::set_scene_nodes(size_t scene, const std::vector<int>& nodes) {
  impl_->m.scenes[scene].nodes = nodes;
}

size_t DocumentEdit::animation_count() const { return impl_->m.animations.size(); }

int DocumentEdit::add_animation(const std::string& name) {
  tinygltf::Animation a;
  a.name = name;
  impl_->m.animations.push_back(a);
  return int(impl_->m.animations.size()) - 1;
}

void DocumentEdit::keep_animations(const std::vector<int>& order) {
  std::vector<tinygltf::Animation> kept;
  for (int a : order) kept.push_back(impl_->m.animations[size_t(a)]);
  impl_->m.animations = std::move(kept);
}

size_t DocumentEdit::channel_count(int anim) const { return impl_->m.animations[size_t(anim)].channels.size(); }

ChannelFacts DocumentEdit::channel(int anim, size_t c) const {
  return channel_facts(impl_->m.animations[size_t(anim)].channels[c]);
}

SamplerFacts DocumentEdit::sampler(int anim, int s) const {
  return sampler_facts(impl_->m.animations[size_t(anim)].samplers[size_t(s)]);
}

size_t DocumentEdit::sampler_users(int anim, int s) const {
  const auto& channels = impl_->m.animations[size_t(anim)].channels;
  return size_t(std::count_if(channels.begin(), channels.end(),
                              [&](const tinygltf::AnimationChannel& x) { return x.sampler == s; }));
}

namespace {

tinygltf::AnimationSampler edit_fresh_sampler(const SamplerFacts& f) {
  tinygltf::AnimationSampler smp;
  smp.input = f.input;
  smp.output = f.output;
  smp.interpolation = f.interpolation;
  return smp;
}

}  // namespace

void DocumentEdit::replace_sampler(int anim, int s, const SamplerFacts& with) {
  tinygltf::AnimationSampler& old = impl_->m.animations[size_t(anim)].samplers[size_t(s)];
  tinygltf::AnimationSampler smp = edit_fresh_sampler(with);
  smp.extras = old.extras;
  old = smp;
}

int DocumentEdit::add_sampler(int anim, const SamplerFacts& smp) {
  auto& samplers = impl_->m.animations[size_t(anim)].samplers;
  samplers.push_back(edit_fresh_sampler(smp));
  return int(samplers.size()) - 1;
}

int DocumentEdit::copy_sampler(int anim, int s, int output) {
  auto& samplers = impl_->m.animations[size_t(anim)].samplers;
  tinygltf::AnimationSampler copy = samplers[size_t(s)];
  copy.output = output;
  samplers.push_back(copy);
  return int(samplers.size()) - 1;
}

void DocumentEdit::set_sampler_output(int anim, int s, int output) {
  impl_->m.animations[size_t(anim)].samplers[size_t(s)].output = output;
}

void DocumentEdit::set_channel_sampler(int anim, size_t c, int s) {
  impl_->m.animations[size_t(anim)].channels[c].sampler = s;
}

void DocumentEdit::add_channel(int anim, int sampler, int node, const std::string& path) {
  tinygltf::AnimationChannel channel;
  channel.sampler = sampler;
  channel.target_node = node;
  channel.target_path = path;
  impl_->m.animations[size_t(anim)].channels.push_back(channel);
}

std::string DocumentEdit::write_glb(const std::string& bin, const std::string& generator) {
  const tinygltf::Model& input = model_of(input_);
  tinygltf::Buffer merged;
  if (!input.buffers.empty()) {
    merged.name = input.buffers[0].name;
    merged.extras = input.buffers[0].extras;
  }
  merged.data.assign(bin.begin(), bin.end());
  impl_->m.buffers.push_back(std::move(merged));
  impl_->m.asset.generator = generator;
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(keep_image_uri, nullptr);
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&impl_->m, out, false, true)) throw OutputError("cannot serialise the rig .glb");
  return out.str();
}

}  // namespace volskin
