#include "formats/rig/rig_edit.h"

#include <algorithm>

#include "gltf/codes.h"

namespace volskin {
namespace {

// The per-component bounds of `count` elements of `width` floats.
void float_bounds(const float* v, size_t count, int width, AccessorSpec& a) {
  a.min.assign(size_t(width), 0.0);
  a.max.assign(size_t(width), 0.0);
  for (int c = 0; c < width; ++c) {
    float lo = v[c], hi = v[c];
    for (size_t i = 1; i < count; ++i) {
      lo = std::min(lo, v[i * size_t(width) + size_t(c)]);
      hi = std::max(hi, v[i * size_t(width) + size_t(c)]);
    }
    a.min[size_t(c)] = lo;
    a.max[size_t(c)] = hi;
  }
}

using namespace gltf_code;

}  // namespace

size_t RigPool::append(const void* p, size_t n) {
  bytes.resize((bytes.size() + 3) / 4 * 4, 0);
  const size_t at = bytes.size();
  bytes.insert(bytes.end(), static_cast<const unsigned char*>(p), static_cast<const unsigned char*>(p) + n);
  return at;
}

RigEdit::RigEdit(const GltfDocument& input) : m(input) {
  // Dense targets share one vertex view, which needs an explicit stride.
  dense.target = kArrayBuffer;
  dense.stride = 12;
  weights.target = kArrayBuffer;
  weights.stride = 16;
}

int RigEdit::push_view(const GlbBuilder::View& v) { return m.add_buffer_view(v.offset, v.length, v.target, v.stride); }

int RigEdit::floats(RigPool& pool, const float* v, size_t count, int width, bool with_bounds) {
  AccessorSpec a;
  a.width = width;
  a.count = count;
  a.byte_offset = pool.append(v, count * size_t(width) * 4);
  if (with_bounds) float_bounds(v, count, width, a);
  const int index = m.add_accessor(a);
  pool.users.push_back({index, DocumentEdit::ViewRole::View});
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
  AccessorSpec a;
  a.width = 3;
  a.count = count;
  float_bounds(val, n, 3, a);
  if (n < count)  // the elements not listed are zero
    for (int c = 0; c < 3; ++c) {
      a.min[size_t(c)] = std::min(a.min[size_t(c)], 0.0);
      a.max[size_t(c)] = std::max(a.max[size_t(c)], 0.0);
    }
  a.sparse_count = n;
  // Sparse indices have no restart value: a byte indexes up to 256 elements.
  if (count <= 256) {
    std::vector<uint8_t> i8(idx, idx + n);
    a.sparse_index_type = kUnsignedByte;
    a.sparse_indices_offset = sparse_indices.append(i8.data(), n);
  } else if (count <= 65536) {
    std::vector<uint16_t> i16(idx, idx + n);
    a.sparse_index_type = kUnsignedShort;
    a.sparse_indices_offset = sparse_indices.append(i16.data(), n * 2);
  } else {
    a.sparse_index_type = kUnsignedInt;
    a.sparse_indices_offset = sparse_indices.append(idx, n * 4);
  }
  a.sparse_values_offset = sparse_values.append(val, n * 12);
  const int index = m.add_accessor(a);
  sparse_indices.users.push_back({index, DocumentEdit::ViewRole::SparseIndices});
  sparse_values.users.push_back({index, DocumentEdit::ViewRole::SparseValues});
  return index;
}

void RigEdit::lay_out_pools() {
  for (RigPool* pool : {&dense, &sparse_indices, &sparse_values, &animation, &weights}) {
    if (pool->bytes.empty()) continue;
    bin.add_view(pool->bytes.data(), pool->bytes.size(), pool->target, pool->stride);
    const int v = push_view(bin.views().back());
    for (const auto& [index, role] : pool->users) m.set_view(index, role, v);
  }
}

void merge_buffers_and_images(const GltfDocument& input, const std::vector<EmbeddedImage>& images, RigEdit& e) {
  std::vector<size_t> base;
  for (size_t b = 0; b < input.buffer_count(); ++b) {
    const std::vector<unsigned char>& data = input.buffer_data(b);
    base.push_back(e.bin.append(data.data(), data.size(), 8));
  }
  e.m.rebase_buffer_views(base);
  for (size_t i = 0; i < input.image_count(); ++i) {
    if (input.image_in_buffer_view(i)) continue;
    const EmbeddedImage& img = images[i];
    if (!img.ok) {
      e.m.set_image_uri(i, img.uri);
      continue;
    }
    e.bin.add_view(img.bytes.data(), img.bytes.size());
    e.m.embed_image(i, e.push_view(e.bin.views().back()), img.mime_type);
  }
}

void assign_meshes(const Character& ch, RigEdit& e) {
  const size_t meshes = e.m.mesh_count();
  std::vector<int> users(meshes, 0), instance_users(meshes, 0);
  for (size_t n = 0; n < e.m.node_count(); ++n)
    if (const int mesh = e.m.node_mesh(n); mesh >= 0 && size_t(mesh) < users.size()) ++users[size_t(mesh)];
  for (const Instance& inst : ch.instances) ++instance_users[size_t(inst.mesh)];
  std::vector<char> claimed(meshes, 0);
  e.mesh_of.resize(ch.instances.size());
  e.node_instance.assign(e.m.node_count(), -1);
  for (size_t i = 0; i < ch.instances.size(); ++i) {
    const Instance& inst = ch.instances[i];
    const size_t mesh = size_t(inst.mesh);
    e.node_instance[size_t(inst.node)] = int(i);
    if (!claimed[mesh] && users[mesh] == instance_users[mesh]) {
      claimed[mesh] = 1;
      e.mesh_of[i] = int(mesh);
    } else {
      e.mesh_of[i] = e.m.copy_input_mesh(mesh);
      e.m.set_node_mesh(size_t(inst.node), e.mesh_of[i]);
    }
  }
}

}  // namespace volskin
