#include "formats/rig/rig_edit.h"

#include <algorithm>

namespace volskin {
namespace {

void bounds(const float* v, size_t count, int width, tinygltf::Accessor& a) {
  a.minValues.assign(size_t(width), 0.0);
  a.maxValues.assign(size_t(width), 0.0);
  for (int c = 0; c < width; ++c) {
    float lo = v[c], hi = v[c];
    for (size_t i = 1; i < count; ++i) {
      lo = std::min(lo, v[i * size_t(width) + size_t(c)]);
      hi = std::max(hi, v[i * size_t(width) + size_t(c)]);
    }
    a.minValues[size_t(c)] = lo;
    a.maxValues[size_t(c)] = hi;
  }
}

int push_accessor(tinygltf::Model& m, tinygltf::Accessor&& a) {
  m.accessors.push_back(std::move(a));
  return int(m.accessors.size()) - 1;
}

}  // namespace

size_t RigPool::append(const void* p, size_t n) {
  bytes.resize((bytes.size() + 3) / 4 * 4, 0);
  const size_t at = bytes.size();
  bytes.insert(bytes.end(), static_cast<const unsigned char*>(p), static_cast<const unsigned char*>(p) + n);
  return at;
}

RigEdit::RigEdit(const tinygltf::Model& input) : m(input) {
  m.buffers.clear();
  // Dense targets share one vertex view, which needs an explicit stride.
  dense.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  dense.stride = 12;
  weights.target = TINYGLTF_TARGET_ARRAY_BUFFER;
  weights.stride = 16;
}

int RigEdit::push_view(const GlbBuilder::View& v) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = v.offset;
  view.byteLength = v.length;
  view.target = v.target;
  view.byteStride = size_t(v.stride);
  m.bufferViews.push_back(view);
  return int(m.bufferViews.size()) - 1;
}

int RigEdit::floats(RigPool& pool, const float* v, size_t count, int width, bool with_bounds) {
  tinygltf::Accessor a;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = width == 1 ? TINYGLTF_TYPE_SCALAR : width == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
  a.count = count;
  a.byteOffset = pool.append(v, count * size_t(width) * 4);
  if (with_bounds) bounds(v, count, width, a);
  const int index = push_accessor(m, std::move(a));
  pool.users.push_back({index, RigPool::View});
  return index;
}

int RigEdit::sparse_vec3(uint32_t count, const std::vector<uint32_t>& local, const std::vector<float>& values) {
  // Sparse blocks need count >= 1, so an all-zero accessor lists element 0
  // with a zero value.
  static const uint32_t zero_index[1] = {0};
  static const float zero_value[3] = {0, 0, 0};
  const bool empty = local.empty();
  const size_t n = empty ? 1 : local.size();
  const uint32_t* idx = empty ? zero_index : local.data();
  const float* val = empty ? zero_value : values.data();
  tinygltf::Accessor a;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = count;
  bounds(val, n, 3, a);
  if (n < count)  // the elements not listed are zero
    for (int c = 0; c < 3; ++c) {
      a.minValues[size_t(c)] = std::min(a.minValues[size_t(c)], 0.0);
      a.maxValues[size_t(c)] = std::max(a.maxValues[size_t(c)], 0.0);
    }
  a.sparse.isSparse = true;
  a.sparse.count = int(n);
  // Sparse indices have no restart value: a byte indexes up to 256 elements.
  if (count <= 256) {
    std::vector<uint8_t> i8(idx, idx + n);
    a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    a.sparse.indices.byteOffset = int(sparse_indices.append(i8.data(), n));
  } else if (count <= 65536) {
    std::vector<uint16_t> i16(idx, idx + n);
    a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    a.sparse.indices.byteOffset = int(sparse_indices.append(i16.data(), n * 2));
  } else {
    a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.sparse.indices.byteOffset = int(sparse_indices.append(idx, n * 4));
  }
  a.sparse.values.byteOffset = int(sparse_values.append(val, n * 12));
  const int index = push_accessor(m, std::move(a));
  sparse_indices.users.push_back({index, RigPool::SparseIndices});
  sparse_values.users.push_back({index, RigPool::SparseValues});
  return index;
}

void RigEdit::lay_out_pools() {
  for (RigPool* pool : {&dense, &sparse_indices, &sparse_values, &animation, &weights}) {
    if (pool->bytes.empty()) continue;
    bin.add_view(pool->bytes.data(), pool->bytes.size(), pool->target, pool->stride);
    const int v = push_view(bin.views().back());
    for (const auto& [index, role] : pool->users) {
      tinygltf::Accessor& a = m.accessors[size_t(index)];
      if (role == RigPool::View) a.bufferView = v;
      else if (role == RigPool::SparseIndices) a.sparse.indices.bufferView = v;
      else a.sparse.values.bufferView = v;
    }
  }
}

void merge_buffers_and_images(const tinygltf::Model& input, const std::vector<EmbeddedImage>& images, RigEdit& e) {
  std::vector<size_t> base;
  for (const auto& b : input.buffers) base.push_back(e.bin.append(b.data.data(), b.data.size(), 8));
  for (auto& view : e.m.bufferViews)
    if (view.buffer >= 0 && size_t(view.buffer) < base.size()) {
      view.byteOffset += base[size_t(view.buffer)];
      view.buffer = 0;
    }
  for (size_t i = 0; i < e.m.images.size(); ++i) {
    tinygltf::Image& image = e.m.images[i];
    if (image.bufferView >= 0) continue;
    const EmbeddedImage& img = images[i];
    if (!img.ok) {
      image.uri = img.uri;
      continue;
    }
    e.bin.add_view(img.bytes.data(), img.bytes.size());
    image.bufferView = e.push_view(e.bin.views().back());
    image.uri.clear();
    image.mimeType = img.mime_type;
  }
}

void assign_meshes(const tinygltf::Model& input, const Character& ch, RigEdit& e) {
  std::vector<int> users(e.m.meshes.size(), 0), instance_users(e.m.meshes.size(), 0);
  for (const auto& node : e.m.nodes)
    if (node.mesh >= 0 && size_t(node.mesh) < users.size()) ++users[size_t(node.mesh)];
  for (const Instance& inst : ch.instances) ++instance_users[size_t(inst.mesh)];
  std::vector<char> claimed(e.m.meshes.size(), 0);
  e.mesh_of.resize(ch.instances.size());
  e.node_instance.assign(e.m.nodes.size(), -1);
  for (size_t i = 0; i < ch.instances.size(); ++i) {
    const Instance& inst = ch.instances[i];
    const size_t mesh = size_t(inst.mesh);
    e.node_instance[size_t(inst.node)] = int(i);
    if (!claimed[mesh] && users[mesh] == instance_users[mesh]) {
      claimed[mesh] = 1;
      e.mesh_of[i] = int(mesh);
    } else {
      e.m.meshes.push_back(input.meshes[mesh]);
      e.mesh_of[i] = int(e.m.meshes.size()) - 1;
      e.m.nodes[size_t(inst.node)].mesh = e.mesh_of[i];
    }
  }
}

}  // namespace volskin
