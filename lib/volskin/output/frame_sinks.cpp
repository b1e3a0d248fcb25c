// The built-in sinks: OBJ frames, glb frames, the rig, and none (the
// vertex animation textures are in vat_sink.cpp).
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "core/file_util.h"
#include "core/float_format.h"
#include "gltf/document.h"
#include "output/bake_folder.h"
#include "output/glb_sequence.h"
#include "output/obj_materials.h"
#include "output/obj_writer.h"
#include "output/point_cache_sink.h"
#include "output/rig_writer.h"
#include "output/vat_sink.h"
#include "volskin/character.h"
#include "volskin/errors.h"
#include "volskin/frame_sink.h"

namespace volskin {
namespace {

std::string in_folder(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

// Frame files first <= k < end of a sequence in `dir`, those that exist.
void remove_frames(const std::string& dir, const char* ext, size_t first, size_t end) {
  for (size_t k = first; k < end; ++k) std::remove(in_folder(dir, frame_file_name(k, ext)).c_str());
}

class ObjSequenceSink : public FrameSink {
public:
  explicit ObjSequenceSink(const SinkSpec& spec)
      : dir_(spec.output_dir), first_(spec.first_frame), frames_(spec.times.size()),
        vertices_(spec.character->vertex_count()), triangles_(spec.character->triangle_count()),
        materials_(make_obj_materials(*spec.character, warnings_)), writer_(*spec.character, materials_) {}
  SinkNeeds needs() const override { return {.normals = true}; }
  void write(const FrameView& f, std::string& buffer) override {
    std::string header = "# volskin frame " + std::to_string(f.index) + " time ";
    append_double(header, f.time);
    header += '\n';
    writer_.format(f.positions, f.normals, header, buffer);
    // Once the bake holds the folder (the sink is made before it is prepared).
    std::call_once(materials_written_, [&] { write_obj_material_files(materials_, dir_); });
    write_file_atomic(in_folder(dir_, frame_file_name(f.index, "obj")), buffer);
  }
  std::string output() const override { return dir_; }
  std::vector<std::string> warnings() const override { return warnings_; }
  // Frame files are named by grid index: position k of the bake is frame first_ + k.
  void discard_from(size_t first) override {
    remove_frames(dir_, "obj", first_ + first, first_ + frames_);
    if (first == 0)  // nothing of this bake is left, its materials neither
      for (const ObjFile& f : materials_.files) std::remove(in_folder(dir_, f.name).c_str());
  }
  // Measured on the elbow: ~125 bytes per vertex (v, vn, vt), ~40 per face.
  uint64_t estimated_bytes(size_t frames) const override {
    uint64_t bytes = uint64_t(frames) * (uint64_t(vertices_) * 130 + uint64_t(triangles_) * 40);
    for (const ObjFile& f : materials_.files) bytes += f.bytes.size();
    return bytes;
  }

private:
  std::string dir_;
  size_t first_, frames_;
  uint32_t vertices_, triangles_;
  std::vector<std::string> warnings_;  // before materials_: filled while they are made
  ObjMaterials materials_;
  std::once_flag materials_written_;
  ObjWriter writer_;
};

class GlbSequenceSink : public FrameSink {
public:
  explicit GlbSequenceSink(const SinkSpec& spec)
      : dir_(spec.output_dir), first_(spec.first_frame), frames_(spec.times.size()),
        vertices_(spec.character->vertex_count()), writer_(*spec.character, nullptr, spec.embed_images) {}
  SinkNeeds needs() const override { return {.normals = true, .quantized_positions = true}; }
  void quantize(double* p) const override { round_to_float32(p, size_t(vertices_) * 3, p); }
  void write(const FrameView& f, std::string& buffer) override {
    writer_.format(f.positions, f.normals, buffer);
    // The shared images, once the bake holds the folder (as the OBJ materials).
    std::call_once(images_written_, [&] {
      for (const ObjFile& i : writer_.image_files()) write_file_atomic(in_folder(dir_, i.name), i.bytes);
    });
    write_file_atomic(in_folder(dir_, frame_file_name(f.index, "glb")), buffer);
  }
  std::string output() const override { return dir_; }
  std::vector<std::string> warnings() const override { return writer_.warnings(); }
  void discard_from(size_t first) override {
    remove_frames(dir_, "glb", first_ + first, first_ + frames_);
    if (first == 0)
      for (const ObjFile& i : writer_.image_files()) std::remove(in_folder(dir_, i.name).c_str());
  }
  uint64_t estimated_bytes(size_t frames) const override {
    uint64_t bytes = uint64_t(frames) * writer_.size();
    for (const ObjFile& i : writer_.image_files()) bytes += i.bytes.size();
    return bytes;
  }

private:
  std::string dir_;
  size_t first_, frames_;
  uint32_t vertices_;
  GlbSequenceWriter writer_;
  std::once_flag images_written_;
};

class RigSink : public FrameSink {
public:
  explicit RigSink(const SinkSpec& spec)
      : path_(in_folder(spec.output_dir, std::filesystem::path(spec.character->source).stem().string() + ".glb")),
        source_(spec.character->source), source_document_(spec.character->document),
        vertices_(spec.character->vertex_count()), storage_(spec.rig_storage),
        first_(spec.first_frame),
        writer_(*spec.character, spec.clip, spec.times,
                {spec.first_frame, spec.time_before, spec.time_after, spec.rig_baked_clip_only, spec.axes}),
        clips_note_(rig_clips_note(*spec.character, spec.clip, spec.rig_baked_clip_only)) {}
  SinkNeeds needs() const override { return {.bind_deltas = true}; }
  void write(const FrameView& f, std::string&) override {
    check_rig_deltas(source_, f.index, f.bind_deltas, vertices_);
    writer_.set_frame(f.index - first_, f.bind_deltas);
  }
  // The input's buffers, and an upper bound of the targets: 12 bytes per
  // vertex and frame dense, 16 sparse (an index beside each delta).
  uint64_t estimated_bytes(size_t frames) const override {
    uint64_t input = 0;
    if (source_document_)
      for (const auto& b : source_document_->model.buffers) input += b.data.size();
    return input + uint64_t(frames) * vertices_ * (storage_ == MorphStorage::Sparse ? 16 : 12);
  }
  void finish() override { write_file_atomic(path_, writer_.finish(storage_)); }
  std::string output() const override { return path_; }
  std::vector<std::string> warnings() const override {
    std::vector<std::string> w = writer_.warnings();
    if (!clips_note_.empty()) w.push_back(clips_note_);
    return w;
  }

private:
  std::string path_, source_;
  std::shared_ptr<const GltfDocument> source_document_;
  uint32_t vertices_;
  MorphStorage storage_;
  size_t first_;
  RigWriter writer_;
  std::string clips_note_;
};

class NoSink : public FrameSink {
public:
  SinkNeeds needs() const override { return {}; }
  void write(const FrameView&, std::string&) override {}
  std::string output() const override { return ""; }
};

}  // namespace

void check_rig_deltas(const std::string& source, size_t frame, const double* deltas, uint32_t vertices) {
  // The morph deltas are float32: one beyond its range would be written as inf.
  for (size_t i = 0; i < size_t(vertices) * 3; ++i)
    if (!(std::abs(deltas[i]) <= double(FLT_MAX)))
      throw InputError(source, "", "frame " + std::to_string(frame) + ": the correction of vertex " +
                                       std::to_string(i / 3) + " in bind space does not fit the rig's float32");
}

std::unique_ptr<FrameSink> make_frame_sink(const SinkSpec& spec) {
  if (spec.format != OutputFormat::None && !spec.character)
    throw InternalError("make_frame_sink: the sink needs the character");
  switch (spec.format) {
    case OutputFormat::Obj: return std::make_unique<ObjSequenceSink>(spec);
    case OutputFormat::Glb: return std::make_unique<GlbSequenceSink>(spec);
    case OutputFormat::Rig: return std::make_unique<RigSink>(spec);
    case OutputFormat::Vat: return make_vat_sink(spec);
    case OutputFormat::Pc2:
    case OutputFormat::Mdd: return make_point_cache_sink(spec);
    case OutputFormat::None: break;
  }
  return std::make_unique<NoSink>();
}

}  // namespace volskin
