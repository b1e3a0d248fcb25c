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
#include "output/bake_folder.h"
#include "output/glb_sequence.h"
#include "output/obj_writer.h"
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

// Frame files k >= first of a sequence in `dir`, those that exist.
void remove_frames(const std::string& dir, const char* ext, size_t first, size_t frames) {
  for (size_t k = first; k < frames; ++k) std::remove(in_folder(dir, frame_file_name(k, ext)).c_str());
}

class ObjSequenceSink : public FrameSink {
public:
  explicit ObjSequenceSink(const SinkSpec& spec)
      : dir_(spec.output_dir), frames_(spec.times.size()), vertices_(spec.character->vertex_count()),
        triangles_(spec.character->triangle_count()), writer_(*spec.character) {}
  SinkNeeds needs() const override { return {.normals = true}; }
  void write(const FrameView& f, std::string& buffer) override {
    std::string header = "# volskin frame " + std::to_string(f.index) + " time ";
    append_double(header, f.time);
    header += '\n';
    writer_.format(f.positions, f.normals, header, buffer);
    write_file_atomic(in_folder(dir_, frame_file_name(f.index, "obj")), buffer);
  }
  std::string output() const override { return dir_; }
  void discard_from(size_t first) override { remove_frames(dir_, "obj", first, frames_); }
  // Measured on the elbow: ~125 bytes per vertex (v, vn, vt), ~40 per face.
  uint64_t estimated_bytes(size_t frames) const override {
    return uint64_t(frames) * (uint64_t(vertices_) * 130 + uint64_t(triangles_) * 40);
  }

private:
  std::string dir_;
  size_t frames_;
  uint32_t vertices_, triangles_;
  ObjWriter writer_;
};

class GlbSequenceSink : public FrameSink {
public:
  explicit GlbSequenceSink(const SinkSpec& spec)
      : dir_(spec.output_dir), frames_(spec.times.size()), vertices_(spec.character->vertex_count()),
        writer_(*spec.character) {}
  SinkNeeds needs() const override { return {.normals = true, .quantized_positions = true}; }
  void quantize(double* p) const override { round_to_float32(p, size_t(vertices_) * 3, p); }
  void write(const FrameView& f, std::string& buffer) override {
    writer_.format(f.positions, f.normals, buffer);
    write_file_atomic(in_folder(dir_, frame_file_name(f.index, "glb")), buffer);
  }
  std::string output() const override { return dir_; }
  std::vector<std::string> warnings() const override { return writer_.warnings(); }
  void discard_from(size_t first) override { remove_frames(dir_, "glb", first, frames_); }
  uint64_t estimated_bytes(size_t frames) const override { return uint64_t(frames) * writer_.size(); }

private:
  std::string dir_;
  size_t frames_;
  uint32_t vertices_;
  GlbSequenceWriter writer_;
};

class RigSink : public FrameSink {
public:
  explicit RigSink(const SinkSpec& spec)
      : path_(in_folder(spec.output_dir, std::filesystem::path(spec.character->source).stem().string() + ".glb")),
        source_(spec.character->source), vertices_(spec.character->vertex_count()), storage_(spec.rig_storage),
        writer_(*spec.character, spec.clip, spec.times) {}
  SinkNeeds needs() const override { return {.bind_deltas = true}; }
  void write(const FrameView& f, std::string&) override {
    // The morph deltas are float32: one beyond its range would be written as inf.
    for (size_t i = 0; i < size_t(vertices_) * 3; ++i)
      if (!(std::abs(f.bind_deltas[i]) <= double(FLT_MAX)))
        throw InputError(source_, "", "frame " + std::to_string(f.index) + ": the correction of vertex " +
                                          std::to_string(i / 3) + " in bind space does not fit the rig's float32");
    writer_.set_frame(f.index, f.bind_deltas);
  }
  // Dense targets: 12 bytes per vertex and frame (sparse ones are smaller).
  uint64_t estimated_bytes(size_t frames) const override { return uint64_t(frames) * vertices_ * 12; }
  void finish() override { write_file_atomic(path_, writer_.finish(storage_)); }
  std::string output() const override { return path_; }
  std::vector<std::string> warnings() const override { return writer_.warnings(); }

private:
  std::string path_, source_;
  uint32_t vertices_;
  MorphStorage storage_;
  RigWriter writer_;
};

class NoSink : public FrameSink {
public:
  SinkNeeds needs() const override { return {}; }
  void write(const FrameView&, std::string&) override {}
  std::string output() const override { return ""; }
};

}  // namespace

std::unique_ptr<FrameSink> make_frame_sink(const SinkSpec& spec) {
  if (spec.format != OutputFormat::None && !spec.character)
    throw std::invalid_argument("make_frame_sink: the sink needs the character");
  switch (spec.format) {
    case OutputFormat::Obj: return std::make_unique<ObjSequenceSink>(spec);
    case OutputFormat::Glb: return std::make_unique<GlbSequenceSink>(spec);
    case OutputFormat::Rig: return std::make_unique<RigSink>(spec);
    case OutputFormat::Vat: return make_vat_sink(spec);
    case OutputFormat::None: break;
  }
  return std::make_unique<NoSink>();
}

}  // namespace volskin
