#include "volskin/rig_writer.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "volskin/accessor.h"
#include "volskin/errors.h"
#include "volskin/gltf_images.h"
#include "volskin/pose.h"

namespace volskin {
namespace {

void align(std::vector<unsigned char>& v, size_t a) { v.resize((v.size() + a - 1) / a * a, 0); }

// Bytes for one bufferView of the merged buffer. Accessors are created before
// the views exist, so each remembers where its view index goes.
struct Pool {
  enum Role { View, SparseIndices, SparseValues };
  std::vector<unsigned char> bytes;
  int target = 0, stride = 0;
  std::vector<std::pair<int, Role>> users;  // accessor index, which of its bufferView fields

  size_t append(const void* p, size_t n) {
    align(bytes, 4);
    const size_t at = bytes.size();
    bytes.insert(bytes.end(), static_cast<const unsigned char*>(p), static_cast<const unsigned char*>(p) + n);
    return at;
  }
};

struct Builder {
  tinygltf::Model& m;
  Pool sparse_indices, sparse_values, dense, animation;

  explicit Builder(tinygltf::Model& model) : m(model) {
    // Dense targets share one vertex view, which needs an explicit stride.
    dense.target = TINYGLTF_TARGET_ARRAY_BUFFER;
    dense.stride = 12;
  }

  static void bounds(const float* v, size_t count, int width, tinygltf::Accessor& a) {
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

  int push(tinygltf::Accessor&& a) {
    m.accessors.push_back(std::move(a));
    return int(m.accessors.size()) - 1;
  }

  /// Tightly packed float SCALAR (width 1) or VEC3 (width 3) data.
  int floats(Pool& pool, const float* v, size_t count, int width, bool with_bounds) {
    tinygltf::Accessor a;
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = width == 1 ? TINYGLTF_TYPE_SCALAR : TINYGLTF_TYPE_VEC3;
    a.count = count;
    a.byteOffset = pool.append(v, count * size_t(width) * 4);
    if (with_bounds) bounds(v, count, width, a);
    const int index = push(std::move(a));
    pool.users.push_back({index, Pool::View});
    return index;
  }

  /// A VEC3 float accessor of `count` elements, zero but for the `n` listed
  /// ones (`local` increasing, 3 values each). Sparse blocks need count >= 1,
  /// so an all-zero accessor lists element 0 with a zero value.
  int sparse_vec3(uint32_t count, const std::vector<uint32_t>& local, const std::vector<float>& values) {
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
    const int index = push(std::move(a));
    sparse_indices.users.push_back({index, Pool::SparseIndices});
    sparse_values.users.push_back({index, Pool::SparseValues});
    return index;
  }

  /// Appends the pools to `data` as bufferViews and points their users at them.
  void lay_out(std::vector<unsigned char>& data) {
    for (Pool* pool : {&dense, &sparse_indices, &sparse_values, &animation}) {
      if (pool->bytes.empty()) continue;
      align(data, 4);
      tinygltf::BufferView view;
      view.buffer = 0;
      view.byteOffset = data.size();
      view.byteLength = pool->bytes.size();
      view.target = pool->target;
      view.byteStride = size_t(pool->stride);
      data.insert(data.end(), pool->bytes.begin(), pool->bytes.end());
      m.bufferViews.push_back(view);
      const int v = int(m.bufferViews.size()) - 1;
      for (const auto& [index, role] : pool->users) {
        tinygltf::Accessor& a = m.accessors[size_t(index)];
        if (role == Pool::View) a.bufferView = v;
        else if (role == Pool::SparseIndices) a.sparse.indices.bufferView = v;
        else a.sparse.values.bufferView = v;
      }
    }
  }
};

Interpolation interpolation_of(const std::string& s) {
  if (s == "STEP") return Interpolation::Step;
  if (s == "CUBICSPLINE") return Interpolation::CubicSpline;
  return Interpolation::Linear;
}

// Weights of the new targets at time t: hat functions on the key times, 1 at
// their own key, 0 at the neighbours', clamped outside.
void hat_weights(const std::vector<float>& keys, double t, float* w) {
  const size_t n = keys.size();
  std::fill(w, w + n, 0.0f);
  if (t <= keys.front()) {
    w[0] = 1;
    return;
  }
  if (t >= keys.back()) {
    w[n - 1] = 1;
    return;
  }
  const size_t k = size_t(std::upper_bound(keys.begin(), keys.end(), float(t)) - keys.begin()) - 1;
  const double a = (t - double(keys[k])) / (double(keys[k + 1]) - double(keys[k]));
  w[k] = float(1 - a);
  w[k + 1] = float(a);
}

void append_target_names(tinygltf::Mesh& mesh, int old_count, size_t new_count) {
  tinygltf::Value& extras = mesh.extras;
  if (extras.Type() == tinygltf::NULL_TYPE) {
    if (old_count) return;  // names for some targets but not others would mislead
    extras = tinygltf::Value(tinygltf::Value::Object{});
  }
  if (!extras.IsObject()) return;
  auto& object = extras.Get<tinygltf::Value::Object>();
  auto it = object.find("targetNames");
  if (it == object.end()) {
    if (old_count) return;
    it = object.emplace("targetNames", tinygltf::Value(tinygltf::Value::Array{})).first;
  }
  if (!it->second.IsArray() || it->second.ArrayLen() != size_t(old_count)) return;
  auto& names = it->second.Get<tinygltf::Value::Array>();
  for (size_t k = 0; k < new_count; ++k) names.push_back(tinygltf::Value("volskin_" + std::to_string(k)));
}

// Leaves images that could not be embedded with their uri instead of
// encoding pixels (there are none: volskin never decodes images).
bool keep_uri(const std::string*, const std::string*, const tinygltf::Image*, bool, std::string*, void*) {
  return false;
}

std::string field(const char* array, size_t i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

}  // namespace

RigWriter::RigWriter(const tinygltf::Model& input, const Character& ch, const std::string& input_path, int clip,
                     std::vector<double> times)
    : input_(input), ch_(ch), input_path_(input_path), clip_(clip), times_(std::move(times)) {
  if (times_.empty()) throw std::invalid_argument("RigWriter: no frame times");
  if (clip_ < -1 || clip_ >= int(input_.animations.size()))
    throw std::invalid_argument("RigWriter: animation " + std::to_string(clip_) + " does not exist");
  for (const Instance& inst : ch_.instances)
    if (inst.node < 0 || size_t(inst.node) >= input_.nodes.size() || input_.nodes[size_t(inst.node)].mesh != inst.mesh ||
        inst.mesh < 0 || size_t(inst.mesh) >= input_.meshes.size())
      throw std::invalid_argument("RigWriter: the Character was not built from this model");
  for (size_t k = 0; k < times_.size(); ++k) {
    key_times_.push_back(float(times_[k]));
    if (k && !(key_times_[k] > key_times_[k - 1]))
      throw InputError(input_path_, "", "frame times " + std::to_string(times_[k - 1]) + " s and " +
                                            std::to_string(times_[k]) +
                                            " s are the same float32 key time; use a lower frame rate");
  }
  frames_.resize(times_.size());

  ImageReader reader(input_, input_path_);
  images_.resize(input_.images.size());
  for (size_t i = 0; i < input_.images.size(); ++i) {
    if (input_.images[i].bufferView >= 0) continue;
    EmbeddedImage& e = images_[i];
    ImageBytes bytes;
    std::string problem;
    if (reader.read(i, bytes, problem) && !bytes.mime_type.empty()) {
      e.ok = true;
      e.bytes = std::move(bytes.bytes);
      e.mime_type = std::move(bytes.mime_type);
      continue;
    }
    if (problem.empty()) problem = "unknown image format";
    try {
      e.uri = reader.source_uri(i);
    } catch (const InputError&) {
    }
    warnings_.push_back("rig: " + field("images", i) + " not embedded (" + problem + "); the .glb refers to " +
                        (e.uri.rfind("data:", 0) == 0 ? std::string("its data: URI") : "'" + e.uri + "'"));
  }
}

void RigWriter::set_frame(size_t k, const double* deltas) {
  if (k >= frames_.size())
    throw std::out_of_range("RigWriter::set_frame: frame " + std::to_string(k) + " of " +
                            std::to_string(frames_.size()));
  Frame f;
  const uint32_t n = ch_.vertex_count();
  for (uint32_t v = 0; v < n; ++v) {
    const float d[3] = {float(deltas[size_t(v) * 3]), float(deltas[size_t(v) * 3 + 1]),
                        float(deltas[size_t(v) * 3 + 2])};
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) continue;
    f.vertex.push_back(v);
    f.delta.insert(f.delta.end(), d, d + 3);
  }
  frames_[k] = std::move(f);
}

size_t RigWriter::nonzero_deltas() const {
  size_t n = 0;
  for (const Frame& f : frames_) n += f.vertex.size();
  return n;
}

std::string RigWriter::finish(MorphStorage storage) const {
  tinygltf::Model m = input_;
  m.buffers.clear();

  // One buffer: the input's buffers back to back, then everything new.
  std::vector<unsigned char> data;
  std::vector<size_t> base;
  for (const auto& b : input_.buffers) {
    align(data, 8);
    base.push_back(data.size());
    data.insert(data.end(), b.data.begin(), b.data.end());
  }
  for (auto& view : m.bufferViews)
    if (view.buffer >= 0 && size_t(view.buffer) < base.size()) {
      view.byteOffset += base[size_t(view.buffer)];
      view.buffer = 0;
    }
  for (size_t i = 0; i < m.images.size(); ++i) {
    tinygltf::Image& image = m.images[i];
    if (image.bufferView >= 0) continue;
    const EmbeddedImage& e = images_[i];
    if (!e.ok) {
      image.uri = e.uri;
      continue;
    }
    align(data, 4);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = e.bytes.size();
    data.insert(data.end(), e.bytes.begin(), e.bytes.end());
    m.bufferViews.push_back(view);
    image.bufferView = int(m.bufferViews.size()) - 1;
    image.uri.clear();
    image.mimeType = e.mime_type;
  }

  Builder b(m);
  const size_t frames = times_.size();

  // Each skinned node gets a mesh of its own unless it is the mesh's only user.
  std::vector<int> users(m.meshes.size(), 0), instance_users(m.meshes.size(), 0);
  for (const auto& node : m.nodes)
    if (node.mesh >= 0 && size_t(node.mesh) < users.size()) ++users[size_t(node.mesh)];
  for (const Instance& inst : ch_.instances) ++instance_users[size_t(inst.mesh)];
  std::vector<char> claimed(m.meshes.size(), 0);
  std::vector<int> mesh_of(ch_.instances.size());
  std::vector<int> node_instance(m.nodes.size(), -1);
  for (size_t i = 0; i < ch_.instances.size(); ++i) {
    const Instance& inst = ch_.instances[i];
    const size_t mesh = size_t(inst.mesh);
    node_instance[size_t(inst.node)] = int(i);
    if (!claimed[mesh] && users[mesh] == instance_users[mesh]) {
      claimed[mesh] = 1;
      mesh_of[i] = int(mesh);
    } else {
      m.meshes.push_back(input_.meshes[mesh]);
      mesh_of[i] = int(m.meshes.size()) - 1;
      m.nodes[size_t(inst.node)].mesh = mesh_of[i];
    }
  }

  // The targets: frame k of every primitive of every skinned node.
  std::vector<uint32_t> local;
  std::vector<float> values, dense;
  for (const PrimitiveRange& r : ch_.primitives) {
    tinygltf::Primitive& prim = m.meshes[size_t(mesh_of[size_t(r.instance)])].primitives[size_t(r.primitive)];
    for (size_t k = 0; k < frames; ++k) {
      const Frame& f = frames_[k];
      const auto lo = std::lower_bound(f.vertex.begin(), f.vertex.end(), r.first_vertex);
      const auto hi = std::lower_bound(lo, f.vertex.end(), r.first_vertex + r.vertex_count);
      const size_t first = size_t(lo - f.vertex.begin()), n = size_t(hi - lo);
      // Sparse: a 1, 2 or 4 byte index and 12 bytes of value per listed vertex.
      const size_t index_bytes = r.vertex_count <= 256 ? 1 : r.vertex_count <= 65536 ? 2 : 4;
      const bool sparse = storage == MorphStorage::Sparse ||
                          (storage == MorphStorage::Smallest &&
                           std::max<size_t>(n, 1) * (12 + index_bytes) < size_t(r.vertex_count) * 12);
      int accessor;
      if (sparse) {
        local.clear();
        for (auto it = lo; it != hi; ++it) local.push_back(*it - r.first_vertex);
        values.assign(f.delta.begin() + long(first * 3), f.delta.begin() + long((first + n) * 3));
        accessor = b.sparse_vec3(r.vertex_count, local, values);
      } else {
        dense.assign(size_t(r.vertex_count) * 3, 0.0f);
        for (size_t e = first; e < first + n; ++e)
          std::copy_n(f.delta.begin() + long(e * 3), 3, dense.begin() + long((f.vertex[e] - r.first_vertex) * 3));
        accessor = b.floats(b.dense, dense.data(), r.vertex_count, 3, true);
      }
      prim.targets.push_back({{"POSITION", accessor}});
    }
  }

  for (size_t i = 0; i < ch_.instances.size(); ++i) {
    const Instance& inst = ch_.instances[i];
    const size_t old_count = size_t(inst.morph_target_count);
    tinygltf::Mesh& mesh = m.meshes[size_t(mesh_of[i])];
    if (!mesh.weights.empty()) mesh.weights.resize(old_count + frames, 0.0);
    tinygltf::Node& node = m.nodes[size_t(inst.node)];
    if (!node.weights.empty()) node.weights.resize(old_count + frames, 0.0);
    append_target_names(mesh, inst.morph_target_count, frames);
  }

  // The baked clip's weights channels, one per skinned node.
  int anim = clip_;
  if (anim < 0 && frames > 1) {
    tinygltf::Animation a;
    a.name = "volskin";
    m.animations.push_back(a);
    anim = int(m.animations.size()) - 1;
  }
  if (anim < 0) {
    // No animation: the single frame's correction is the default pose.
    for (const Instance& inst : ch_.instances) {
      tinygltf::Node& node = m.nodes[size_t(inst.node)];
      node.weights = inst.default_weights;
      node.weights.push_back(1.0);
    }
  } else {
    tinygltf::Animation& a = m.animations[size_t(anim)];
    const std::string af = field("animations", size_t(anim));
    int plain_times = -1;  // t_k, shared by the channels that merge nothing
    for (const Instance& inst : ch_.instances) {
      const size_t old_count = size_t(inst.morph_target_count), width = old_count + frames;
      int c = -1;
      for (size_t j = 0; j < a.channels.size() && c < 0; ++j)
        if (a.channels[j].target_node == inst.node && a.channels[j].target_path == "weights") c = int(j);

      std::vector<double> keys;
      Channel old;
      if (c >= 0) {
        const size_t s = size_t(a.channels[size_t(c)].sampler);
        const tinygltf::AnimationSampler& smp = input_.animations[size_t(anim)].samplers[s];
        const std::string sf = af + "." + field("samplers", s);
        old.path = ChannelPath::Weights;
        old.interpolation = interpolation_of(smp.interpolation);
        old.width = int(old_count);
        old.times = read_accessor(input_, smp.input, input_path_, sf + ".input").values;
        old.values = read_accessor(input_, smp.output, input_path_, sf + ".output").values;
        keys = old.times;
        if (old.interpolation == Interpolation::Step)
          for (size_t j = 1; j < old.times.size(); ++j) {
            const float before = std::nextafter(float(old.times[j]), -INFINITY);
            if (double(before) > old.times[j - 1]) keys.push_back(before);
          }
      }
      for (float t : key_times_) keys.push_back(t);
      std::sort(keys.begin(), keys.end());
      keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

      std::vector<float> out(keys.size() * width);
      std::vector<double> old_w(old_count);
      for (size_t j = 0; j < keys.size(); ++j) {
        float* row = out.data() + j * width;
        if (c >= 0) sample_channel(old, keys[j], old_w.data());
        else old_w = inst.default_weights;
        for (size_t t = 0; t < old_count; ++t) row[t] = float(old_w[t]);
        hat_weights(key_times_, keys[j], row + old_count);
      }
      int input_accessor;
      if (c < 0 && plain_times >= 0) {
        input_accessor = plain_times;
      } else {
        std::vector<float> kf(keys.begin(), keys.end());
        input_accessor = b.floats(b.animation, kf.data(), kf.size(), 1, true);
        if (c < 0) plain_times = input_accessor;
      }
      const int output_accessor = b.floats(b.animation, out.data(), out.size(), 1, false);

      tinygltf::AnimationSampler smp;
      smp.input = input_accessor;
      smp.output = output_accessor;
      smp.interpolation = "LINEAR";
      if (c >= 0) {
        const int s = a.channels[size_t(c)].sampler;
        const long sharing = std::count_if(a.channels.begin(), a.channels.end(),
                                           [&](const tinygltf::AnimationChannel& x) { return x.sampler == s; });
        if (sharing == 1) {
          smp.extras = a.samplers[size_t(s)].extras;
          a.samplers[size_t(s)] = smp;
        } else {
          a.samplers.push_back(smp);
          a.channels[size_t(c)].sampler = int(a.samplers.size()) - 1;
        }
      } else {
        a.samplers.push_back(smp);
        tinygltf::AnimationChannel channel;
        channel.sampler = int(a.samplers.size()) - 1;
        channel.target_node = inst.node;
        channel.target_path = "weights";
        a.channels.push_back(channel);
      }
    }
  }

  // Weights channels of the skinned nodes in the other animations: zeros for
  // the new targets.
  for (size_t ai = 0; ai < input_.animations.size(); ++ai) {
    if (int(ai) == clip_) continue;
    tinygltf::Animation& a = m.animations[ai];
    for (size_t j = 0; j < a.channels.size(); ++j) {
      tinygltf::AnimationChannel& channel = a.channels[j];
      if (channel.target_path != "weights" || channel.target_node < 0 ||
          size_t(channel.target_node) >= node_instance.size() || node_instance[size_t(channel.target_node)] < 0)
        continue;
      const Instance& inst = ch_.instances[size_t(node_instance[size_t(channel.target_node)])];
      const size_t old_count = size_t(inst.morph_target_count), width = old_count + frames;
      const int s = channel.sampler;
      const std::string sf = field("animations", ai) + "." + field("samplers", size_t(s));
      const std::vector<double> v =
          read_accessor(input_, input_.animations[ai].samplers[size_t(s)].output, input_path_, sf + ".output").values;
      const size_t blocks = v.size() / old_count;  // keys, or 3 per key for CUBICSPLINE
      std::vector<float> out(blocks * width, 0.0f);
      for (size_t k = 0; k < blocks; ++k)
        for (size_t t = 0; t < old_count; ++t) out[k * width + t] = float(v[k * old_count + t]);
      const int output_accessor = b.floats(b.animation, out.data(), out.size(), 1, false);
      const long sharing = std::count_if(a.channels.begin(), a.channels.end(),
                                         [&](const tinygltf::AnimationChannel& x) { return x.sampler == s; });
      if (sharing == 1) {
        a.samplers[size_t(s)].output = output_accessor;
      } else {
        tinygltf::AnimationSampler copy = a.samplers[size_t(s)];
        copy.output = output_accessor;
        a.samplers.push_back(copy);
        channel.sampler = int(a.samplers.size()) - 1;
      }
    }
  }

  b.lay_out(data);
  tinygltf::Buffer merged;
  if (!input_.buffers.empty()) {
    merged.name = input_.buffers[0].name;
    merged.extras = input_.buffers[0].extras;
  }
  merged.data = std::move(data);
  m.buffers.push_back(std::move(merged));
  m.asset.generator = input_.asset.generator.empty() ? "volskin" : "volskin, from " + input_.asset.generator;

  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(keep_uri, nullptr);
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&m, out, false, true)) throw OutputError("cannot serialise the rig .glb");
  return out.str();
}

}  // namespace volskin
