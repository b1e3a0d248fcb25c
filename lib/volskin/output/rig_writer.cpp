#include "output/rig_writer.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/strings.h"
#include "gltf/document.h"
#include "gltf/images.h"
#include "output/rig_axes.h"
#include "output/rig_marker.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

const GltfDocument& document_of(const Character& ch) {
  if (!ch.document) throw InternalError("RigWriter: the character has no input document");
  return *ch.document;
}

std::string field(const char* array, size_t i) { return field_index(array, i); }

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

}  // namespace

RigWriter::RigWriter(const Character& ch, int clip, std::vector<double> times, RigFrameSpan span)
    : input_(document_of(ch).model), ch_(ch), input_path_(document_of(ch).path), clip_(clip), times_(std::move(times)),
      span_(span) {
  if (times_.empty()) throw InternalError("RigWriter: no frame times");
  if (clip_ < -1 || clip_ >= int(input_.animations.size()))
    throw InternalError("RigWriter: animation " + std::to_string(clip_) + " does not exist");
  for (const Instance& inst : ch_.instances)
    if (inst.node < 0 || size_t(inst.node) >= input_.nodes.size() || input_.nodes[size_t(inst.node)].mesh != inst.mesh ||
        inst.mesh < 0 || size_t(inst.mesh) >= input_.meshes.size())
      throw InternalError("RigWriter: the Character was not built from this model");
  for (size_t k = 0; k < times_.size(); ++k) {
    key_times_.push_back(float(times_[k]));
    if (k && !(key_times_[k] > key_times_[k - 1]))
      throw InputError(input_path_, "", "frame times " + std::to_string(times_[k - 1]) + " s and " +
                                            std::to_string(times_[k]) +
                                            " s are the same float32 key time; use a lower frame rate");
  }
  for (double t : {span_.time_before, span_.time_after})
    if (!std::isnan(t) && (float(t) == key_times_.front() || float(t) == key_times_.back()))
      throw InputError(input_path_, "", "frame times " + std::to_string(t) +
                                            " s and a selected frame's are the same float32 key time; use a lower frame rate");
  frames_.resize(times_.size());

  ImageReader reader(input_, input_path_);
  images_.resize(input_.images.size());
  for (size_t i = 0; i < input_.images.size(); ++i) {
    if (input_.images[i].bufferView >= 0) continue;
    EmbeddedImage& e = images_[i];
    ImageBytes bytes;
    std::string problem;
    if (reader.read_for_embedding(i, bytes, problem)) {
      e.ok = true;
      e.bytes = std::move(bytes.bytes);
      e.mime_type = std::move(bytes.mime_type);
      continue;
    }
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
    throw InternalError("RigWriter::set_frame: frame " + std::to_string(k) + " of " +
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

void RigWriter::add_morph_targets(MorphStorage storage, RigEdit& e) const {
  // Frame k of every primitive of every skinned node.
  std::vector<uint32_t> local;
  std::vector<float> values, dense;
  for (const PrimitiveRange& r : ch_.primitives) {
    tinygltf::Primitive& prim = e.m.meshes[size_t(e.mesh_of[size_t(r.instance)])].primitives[size_t(r.primitive)];
    for (const Frame& f : frames_) {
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
        accessor = e.sparse_vec3(r.vertex_count, local, values);
      } else {
        dense.assign(size_t(r.vertex_count) * 3, 0.0f);
        for (size_t k = first; k < first + n; ++k)
          std::copy_n(f.delta.begin() + long(k * 3), 3, dense.begin() + long((f.vertex[k] - r.first_vertex) * 3));
        accessor = e.floats(e.dense, dense.data(), r.vertex_count, 3, true);
      }
      prim.targets.push_back({{"POSITION", accessor}});
    }
  }
}

void RigWriter::extend_defaults(RigEdit& e) const {
  const size_t frames = times_.size();
  for (size_t i = 0; i < ch_.instances.size(); ++i) {
    const Instance& inst = ch_.instances[i];
    const size_t old_count = size_t(inst.morph_target_count);
    tinygltf::Mesh& mesh = e.m.meshes[size_t(e.mesh_of[i])];
    if (!mesh.weights.empty()) mesh.weights.resize(old_count + frames, 0.0);
    tinygltf::Node& node = e.m.nodes[size_t(inst.node)];
    if (!node.weights.empty()) node.weights.resize(old_count + frames, 0.0);
    append_target_names(mesh, inst.morph_target_count, frames);
  }
}

std::string RigWriter::finish(MorphStorage storage) const {
  RigEdit e(input_);
  merge_buffers_and_images(input_, images_, e);
  assign_meshes(input_, ch_, e);
  add_morph_targets(storage, e);
  extend_defaults(e);
  WeightKeys keys{key_times_, float(span_.time_before), float(span_.time_after)};
  add_weights_channels(input_, input_path_, ch_, clip_, keys, !span_.baked_clip_only, e);
  e.lay_out_pools();
  int corrected = clip_ >= 0 ? clip_ : e.m.animations.size() > input_.animations.size() ? int(input_.animations.size()) : -1;
  if (span_.baked_clip_only && corrected >= 0) {
    // The other animations go (their key data stays in the buffer, unused).
    e.m.animations = {e.m.animations[size_t(corrected)]};
    corrected = 0;
  }
  write_rig_marker(e.m, {corrected, span_.first_frame, times_});
  add_axes_root(e.m, span_.axes);

  tinygltf::Buffer merged;
  if (!input_.buffers.empty()) {
    merged.name = input_.buffers[0].name;
    merged.extras = input_.buffers[0].extras;
  }
  merged.data.assign(e.bin.bin().begin(), e.bin.bin().end());
  e.m.buffers.push_back(std::move(merged));
  e.m.asset.generator = input_.asset.generator.empty() ? "volskin" : "volskin, from " + input_.asset.generator;

  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(keep_uri, nullptr);
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&e.m, out, false, true)) throw OutputError("cannot serialise the rig .glb");
  return out.str();
}

std::string rig_clips_note(const Character& ch, int clip, bool baked_clip_only) {
  const size_t n = ch.clips.size();
  if (clip < 0 || n < 2 || baked_clip_only) return "";
  auto name = [&](size_t a) {
    return ch.clips[a].name.empty() ? "animation " + std::to_string(a) : "'" + ch.clips[a].name + "'";
  };
  std::string w = "rig: keeps the input's " + std::to_string(n) + " animations, only " + name(size_t(clip)) + " corrected";
  if (clip != 0) w += "; viewers play the first, " + name(0) + ", unless told otherwise";
  return w + ": --rig-clips baked keeps only " + name(size_t(clip));
}

}  // namespace volskin
