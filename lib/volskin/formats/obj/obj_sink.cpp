// The sink of --format obj: frame_NNNN.obj, coordinates as shortest
// round-trip doubles, with the materials (materials.mtl, texture_*) once.
#include "formats/obj/obj_sink.h"

#include <cstdio>
#include <filesystem>
#include <mutex>

#include "core/file_util.h"
#include "core/float_format.h"
#include "output/bake_folder.h"
#include "output/obj_materials.h"
#include "formats/obj/obj_writer.h"
#include "volskin/character.h"

namespace volskin {
namespace {

std::string obj_in_folder(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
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
    write_file_atomic(obj_in_folder(dir_, frame_file_name(f.index, "obj")), buffer);
  }
  std::string output() const override { return dir_; }
  std::vector<std::string> warnings() const override { return warnings_; }
  // Frame files are named by grid index: position k of the bake is frame first_ + k.
  void discard_from(size_t first) override {
    remove_frame_files(dir_, "obj", first_ + first, first_ + frames_);
    if (first == 0)  // nothing of this bake is left, its materials neither
      for (const ObjFile& f : materials_.files) std::remove(obj_in_folder(dir_, f.name).c_str());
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

}  // namespace

std::unique_ptr<FrameSink> make_obj_sink(const SinkSpec& spec) { return std::make_unique<ObjSequenceSink>(spec); }

}  // namespace volskin
