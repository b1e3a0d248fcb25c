// The sink of --format glb: frame_NNNN.glb, one static mesh per frame
// (float32), the images once beside them unless embedded.
#include "formats/glb/glb_sink.h"

#include <cstdio>
#include <filesystem>
#include <mutex>

#include "core/file_util.h"
#include "core/float_format.h"
#include "output/bake_folder.h"
#include "output/glb_sequence.h"
#include "volskin/character.h"

namespace volskin {
namespace {

std::string glb_in_folder(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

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
      for (const ObjFile& i : writer_.image_files()) write_file_atomic(glb_in_folder(dir_, i.name), i.bytes);
    });
    write_file_atomic(glb_in_folder(dir_, frame_file_name(f.index, "glb")), buffer);
  }
  std::string output() const override { return dir_; }
  std::vector<std::string> warnings() const override { return writer_.warnings(); }
  void discard_from(size_t first) override {
    remove_frame_files(dir_, "glb", first_ + first, first_ + frames_);
    if (first == 0)
      for (const ObjFile& i : writer_.image_files()) std::remove(glb_in_folder(dir_, i.name).c_str());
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

}  // namespace

std::unique_ptr<FrameSink> make_glb_sink(const SinkSpec& spec) { return std::make_unique<GlbSequenceSink>(spec); }

}  // namespace volskin
