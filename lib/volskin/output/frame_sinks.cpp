// The built-in sinks: OBJ frames, glb frames, the rig, and none (the
// vertex animation textures are in vat_sink.cpp).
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
#include "volskin/frame_sink.h"

namespace volskin {
namespace {

std::string in_folder(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

class ObjSequenceSink : public FrameSink {
public:
  explicit ObjSequenceSink(const SinkSpec& spec) : dir_(spec.output_dir), writer_(*spec.character) {}
  SinkNeeds needs() const override { return {.normals = true}; }
  void write(const FrameView& f, std::string& buffer) override {
    std::string header = "# volskin frame " + std::to_string(f.index) + " time ";
    append_double(header, f.time);
    header += '\n';
    writer_.format(f.positions, f.normals, header, buffer);
    write_file_atomic(in_folder(dir_, frame_file_name(f.index, "obj")), buffer);
  }
  std::string output() const override { return dir_; }

private:
  std::string dir_;
  ObjWriter writer_;
};

class GlbSequenceSink : public FrameSink {
public:
  explicit GlbSequenceSink(const SinkSpec& spec)
      : dir_(spec.output_dir), vertices_(spec.character->vertex_count()), writer_(*spec.character) {}
  SinkNeeds needs() const override { return {.normals = true, .quantized_positions = true}; }
  void quantize(double* p) const override { round_to_float32(p, size_t(vertices_) * 3, p); }
  void write(const FrameView& f, std::string& buffer) override {
    writer_.format(f.positions, f.normals, buffer);
    write_file_atomic(in_folder(dir_, frame_file_name(f.index, "glb")), buffer);
  }
  std::string output() const override { return dir_; }
  std::vector<std::string> warnings() const override { return writer_.warnings(); }

private:
  std::string dir_;
  uint32_t vertices_;
  GlbSequenceWriter writer_;
};

class RigSink : public FrameSink {
public:
  explicit RigSink(const SinkSpec& spec)
      : path_(in_folder(spec.output_dir, std::filesystem::path(spec.character->source).stem().string() + ".glb")),
        storage_(spec.rig_storage), writer_(*spec.character, spec.clip, spec.times) {}
  SinkNeeds needs() const override { return {.bind_deltas = true}; }
  void write(const FrameView& f, std::string&) override { writer_.set_frame(f.index, f.bind_deltas); }
  void finish() override { write_file_atomic(path_, writer_.finish(storage_)); }
  std::string output() const override { return path_; }
  std::vector<std::string> warnings() const override { return writer_.warnings(); }

private:
  std::string path_;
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
