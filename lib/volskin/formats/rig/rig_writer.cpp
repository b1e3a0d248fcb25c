#include "formats/rig/rig_writer.h"

#include <algorithm>
#include <stdexcept>

#include "core/strings.h"
#include "formats/rig/rig_axes.h"
#include "formats/rig/rig_marker.h"
#include "gltf/document.h"
#include "gltf/images.h"
#include "gltf/json_view.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

const GltfDocument& document_of(const Character& ch) {
  if (!ch.document) throw InternalError("RigWriter: the character has no input document");
  return *ch.document;
}

std::string field(const char* array, size_t i) { return field_index(array, i); }

// "volskin_<k>" for the new targets in mesh.extras.targetNames, where the
// names stay consistent (all targets named, or none yet and no extras).
void append_target_names(DocumentEdit& m, int mesh, int old_count, size_t new_count) {
  nlohmann::json extras = mesh_extras(m, mesh);
  if (extras.is_null()) {
    if (old_count) return;  // names for some targets but not others would mislead
    extras = nlohmann::json::object();
  }
  if (!extras.is_object()) return;
  auto it = extras.find("targetNames");
  if (it == extras.end()) {
    if (old_count) return;
    it = extras.emplace("targetNames", nlohmann::json::array()).first;
  }
  if (!it->is_array() || it->size() != size_t(old_count)) return;
  for (size_t k = 0; k < new_count; ++k) it->push_back("volskin_" + std::to_string(k));
  set_mesh_extras(m, mesh, extras);
}

}  // namespace

RigWriter::RigWriter(const Character& ch, int clip, std::vector<double> times, RigFrameSpan span)
    : RigWriter(ch, std::vector<RigClipFrames>{{clip, std::move(times), span, ""}}) {}

RigWriter::RigWriter(const Character& ch, std::vector<RigClipFrames> clips) : RigWriter(ch) {
  if (clips.empty()) throw InternalError("RigWriter: no clip");
  for (RigClipFrames& c : clips) add_clip(std::move(c));
}

RigWriter::RigWriter(const Character& ch) : input_(document_of(ch)), ch_(ch), input_path_(document_of(ch).path) {
  for (const Instance& inst : ch_.instances)
    if (inst.node < 0 || size_t(inst.node) >= input_.node_count() || input_.node_mesh(size_t(inst.node)) != inst.mesh ||
        inst.mesh < 0 || size_t(inst.mesh) >= input_.mesh_count())
      throw InternalError("RigWriter: the Character was not built from this model");
  read_images();
}

size_t RigWriter::add_clip(RigClipFrames clip) {
  if (clip.times.empty()) throw InternalError("RigWriter: no frame times");
  if (clip.clip < -1 || clip.clip >= int(input_.animation_count()) || (clip.clip < 0 && !clips_.empty()) ||
      (!clips_.empty() && clips_[0].clip < 0))
    throw InternalError("RigWriter: animation " + std::to_string(clip.clip) + " does not exist or is not the only one");
  for (const RigClipFrames& d : clips_)
    if (d.clip == clip.clip) throw InternalError("RigWriter: animation " + std::to_string(clip.clip) + " twice");
  std::vector<float> keys;
  for (size_t k = 0; k < clip.times.size(); ++k) {
    keys.push_back(float(clip.times[k]));
    if (k && !(keys[k] > keys[k - 1]))
      throw InputError(input_path_, "", "frame times " + std::to_string(clip.times[k - 1]) + " s and " +
                                            std::to_string(clip.times[k]) +
                                            " s are the same float32 key time; use a lower frame rate");
  }
  for (double t : {clip.span.time_before, clip.span.time_after})
    if (!std::isnan(t) && (float(t) == keys.front() || float(t) == keys.back()))
      throw InputError(input_path_, "", "frame times " + std::to_string(t) +
                                            " s and a selected frame's are the same float32 key time; use a lower frame rate");
  key_times_.push_back(std::move(keys));
  first_.push_back(frames_.size());
  frames_.resize(frames_.size() + clip.times.size());
  clips_.push_back(std::move(clip));
  return clips_.size() - 1;
}

void RigWriter::read_images() {
  ImageReader reader(input_);
  images_.resize(input_.image_count());
  for (size_t i = 0; i < input_.image_count(); ++i) {
    if (input_.image_in_buffer_view(i)) continue;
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

void RigWriter::set_frame(size_t c, size_t k, const double* deltas) {
  if (c >= clips_.size() || k >= clips_[c].times.size())
    throw InternalError("RigWriter::set_frame: frame " + std::to_string(k) + " of clip " + std::to_string(c));
  RigFrameDeltas f;
  const uint32_t n = ch_.vertex_count();
  for (uint32_t v = 0; v < n; ++v) {
    // + 0.0f: -0 is stored as +0, so that equal corrections compare equal bit for bit.
    const float d[3] = {float(deltas[size_t(v) * 3]) + 0.0f, float(deltas[size_t(v) * 3 + 1]) + 0.0f,
                        float(deltas[size_t(v) * 3 + 2]) + 0.0f};
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) continue;
    f.vertex.push_back(v);
    f.delta.insert(f.delta.end(), d, d + 3);
  }
  frames_[first_[c] + k] = std::move(f);
}

size_t RigWriter::nonzero_deltas() const {
  size_t n = 0;
  for (const RigFrameDeltas& f : frames_) n += f.vertex.size();
  return n;
}

void RigWriter::add_morph_targets(MorphStorage storage, const std::vector<InstanceTargets>& targets,
                                  RigEdit& e) const {
  // Target j of every primitive of every skinned node: the deltas of its frame.
  std::vector<uint32_t> local;
  std::vector<float> values, dense;
  for (const PrimitiveRange& r : ch_.primitives) {
    const int mesh = e.mesh_of[size_t(r.instance)];
    for (size_t frame : targets[size_t(r.instance)].frame) {
      const RigFrameDeltas& f = frames_[frame];
      size_t first, hi;
      vertex_span(f, r.first_vertex, r.vertex_count, first, hi);
      const size_t n = hi - first;
      // Sparse: a 1, 2 or 4 byte index and 12 bytes of value per listed vertex.
      const size_t index_bytes = r.vertex_count <= 256 ? 1 : r.vertex_count <= 65536 ? 2 : 4;
      const bool sparse = storage == MorphStorage::Sparse ||
                          (storage == MorphStorage::Smallest &&
                           std::max<size_t>(n, 1) * (12 + index_bytes) < size_t(r.vertex_count) * 12);
      int accessor;
      if (sparse) {
        local.clear();
        for (size_t k = first; k < hi; ++k) local.push_back(f.vertex[k] - r.first_vertex);
        values.assign(f.delta.begin() + long(first * 3), f.delta.begin() + long(hi * 3));
        accessor = e.sparse_vec3(r.vertex_count, local, values);
      } else {
        dense.assign(size_t(r.vertex_count) * 3, 0.0f);
        for (size_t k = first; k < hi; ++k)
          std::copy_n(f.delta.begin() + long(k * 3), 3, dense.begin() + long(f.vertex[k] - r.first_vertex) * 3);
        accessor = e.floats(e.dense, dense.data(), r.vertex_count, 3, true);
      }
      e.m.add_position_target(mesh, r.primitive, accessor);
    }
  }
}

void RigWriter::extend_defaults(const std::vector<InstanceTargets>& targets, RigEdit& e) const {
  for (size_t i = 0; i < ch_.instances.size(); ++i) {
    const Instance& inst = ch_.instances[i];
    const size_t old_count = size_t(inst.morph_target_count), added = targets[i].count();
    if (added == 0) continue;
    e.m.extend_mesh_weights(e.mesh_of[i], old_count + added);
    e.m.extend_node_weights(inst.node, old_count + added);
    append_target_names(e.m, e.mesh_of[i], inst.morph_target_count, added);
  }
}

// The marker, and with --rig-clips baked only the corrected animations, in
// the order of clips_ (their key data stays in the buffer, unused).
void RigWriter::write_marker(RigEdit& e) const {
  std::vector<int> corrected;
  for (const RigClipFrames& c : clips_) corrected.push_back(c.clip);
  if (corrected.size() == 1 && corrected[0] < 0 && e.m.animation_count() > input_.animation_count())
    corrected[0] = int(input_.animation_count());  // the new "volskin" animation
  if (clips_.front().span.baked_clip_only && corrected.front() >= 0) {
    e.m.keep_animations(corrected);
    for (size_t a = 0; a < corrected.size(); ++a) corrected[a] = int(a);
  }
  RigMarker marker{corrected[0], clips_[0].span.first_frame, clips_[0].times, {}};
  if (clips_.size() > 1)
    for (size_t c = 0; c < clips_.size(); ++c)
      marker.clips.push_back({corrected[c], clips_[c].span.first_frame, clips_[c].times, clips_[c].folder});
  write_rig_marker(e.m, marker);
}

std::string RigWriter::finish(MorphStorage storage) const {
  if (clips_.empty()) throw InternalError("RigWriter::finish: no clip");
  RigEdit e(input_);
  merge_buffers_and_images(input_, images_, e);
  assign_meshes(ch_, e);
  normalise_skin_weights(ch_, e);
  const std::vector<InstanceTargets> targets = distinct_targets(ch_, frames_);
  add_morph_targets(storage, targets, e);
  extend_defaults(targets, e);
  std::vector<RigClipKeys> keys;
  for (size_t c = 0; c < clips_.size(); ++c)
    keys.push_back({clips_[c].clip,
                    {key_times_[c], float(clips_[c].span.time_before), float(clips_[c].span.time_after)},
                    first_[c]});
  add_weights_channels(ch_, keys, targets, !clips_.front().span.baked_clip_only, e);
  e.lay_out_pools();
  write_marker(e);
  add_axes_root(e.m, clips_.front().span.axes);

  return e.m.write_glb(e.bin.bin(), input_.generator().empty() ? "volskin" : "volskin, from " + input_.generator());
}

std::string rig_clips_note(const Character& ch, int clip, bool baked_clip_only) {
  return clip < 0 ? std::string() : rig_clips_note(ch, std::vector<int>{clip}, baked_clip_only);
}

std::string rig_clips_note(const Character& ch, const std::vector<int>& clips, bool baked_clip_only) {
  const size_t n = ch.clips.size();
  if (clips.empty() || clips.size() >= n || baked_clip_only) return "";
  auto name = [&](size_t a) {
    return ch.clips[a].name.empty() ? "animation " + std::to_string(a) : "'" + ch.clips[a].name + "'";
  };
  std::string list;
  for (int c : clips) list += (list.empty() ? "" : ", ") + name(size_t(c));
  std::string w = "rig: keeps the input's " + std::to_string(n) + " animations, only " + list + " corrected";
  if (clips[0] != 0) w += "; viewers play the first, " + name(0) + ", unless told otherwise";
  return w + ": --rig-clips baked keeps only " + list;
}

}  // namespace volskin
