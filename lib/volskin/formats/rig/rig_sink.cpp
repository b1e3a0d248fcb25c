// The sink of --format rig: <input stem>.glb, the input rig with the
// correction as morph targets, written at finish().
#include "formats/rig/rig_sink.h"

#include <cfloat>
#include <cmath>
#include <filesystem>

#include "core/file_util.h"
#include "gltf/document.h"
#include "formats/rig/rig_writer.h"
#include "volskin/character.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

// <output folder>/<input stem>.glb
std::string rig_path(const SinkSpec& spec) {
  namespace fs = std::filesystem;
  return (fs::path(spec.output_dir) / (fs::path(spec.character->source).stem().string() + ".glb")).string();
}

class RigSink : public FrameSink {
public:
  explicit RigSink(const SinkSpec& spec)
      : path_(rig_path(spec)),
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
    if (source_document_) input = source_document_->buffer_bytes();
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

}  // namespace

void check_rig_deltas(const std::string& source, size_t frame, const double* deltas, uint32_t vertices) {
  // The morph deltas are float32: one beyond its range would be written as inf.
  for (size_t i = 0; i < size_t(vertices) * 3; ++i)
    if (!(std::abs(deltas[i]) <= double(FLT_MAX)))
      throw InputError(source, "", "frame " + std::to_string(frame) + ": the correction of vertex " +
                                       std::to_string(i / 3) + " in bind space does not fit the rig's float32");
}

std::unique_ptr<FrameSink> make_rig_sink(const SinkSpec& spec) { return std::make_unique<RigSink>(spec); }

}  // namespace volskin
