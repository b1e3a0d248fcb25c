// Rig bakes on a farm: a rig is made from every frame, so each task writes its
// frames' bind-space deltas (frame_NNNN.rigdelta: 3 doubles per Character
// vertex, as in memory) and the merge builds the rig from all of them with the
// RigWriter a one-machine bake uses: the same bytes.
#include <cstring>
#include <filesystem>

#include "bake/frame_selection.h"
#include "bake/work_limits.h"
#include "core/file_util.h"
#include "formats/frame_file_sink.h"
#include "formats/rig/farm_rig.h"
#include "formats/rig/rig_writer.h"
#include "output/bake_folder.h"
#include "volskin/errors.h"
#include "volskin/pose.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

class RigDeltaSink : public FrameFileSink {
public:
  explicit RigDeltaSink(const SinkSpec& spec)
      : FrameFileSink(spec, kRigDeltaExtension), source_(spec.character->source),
        vertices_(spec.character->vertex_count()) {}
  SinkNeeds needs() const override { return {.bind_deltas = true}; }
  void write(const FrameView& f, std::string& scratch) override {
    check_rig_deltas(source_, f.index, f.bind_deltas, vertices_);
    scratch.assign(reinterpret_cast<const char*>(f.bind_deltas), size_t(vertices_) * 3 * sizeof(double));
    write_frame_file(f.index, scratch);
  }
  uint64_t estimated_bytes(size_t frames) const override { return uint64_t(frames) * vertices_ * 24; }

private:
  std::string source_;
  uint32_t vertices_;
};

}  // namespace

std::unique_ptr<FrameSink> make_rig_delta_sink(const SinkSpec& spec) { return std::make_unique<RigDeltaSink>(spec); }

bool has_rig_deltas(const std::string& folder) {
  std::error_code ec;
  return fs::is_directory(folder, ec) && !list_frame_files(folder, {".rigdelta"}).empty();
}

namespace {

// The frames first..last of `o`'s clip of `ch` as the rig holds them.
RigClipFrames clip_frames(const Character& ch, const BakeOptions& o, size_t first, size_t last,
                          const std::string& folder) {
  const Clip* clip = find_clip(ch, o.animation);
  const std::vector<double> grid = sample_times(ch, clip, o);
  check_frames_in_grid(ch, clip, {last}, grid.size());
  const std::vector<double> times(grid.begin() + long(first), grid.begin() + long(last) + 1);
  const RigFrameSpan span{first, first > 0 ? grid[first - 1] : NAN, last + 1 < grid.size() ? grid[last + 1] : NAN,
                          o.rig_baked_clip_only, o.axes};
  return {clip ? int(clip - ch.clips.data()) : -1, times, span, folder};
}

// The .rigdelta files of frames first..last in `folder` into clip c of `writer`.
void read_deltas(const std::string& folder, const Character& ch, size_t first, size_t last, size_t c,
                 RigWriter& writer) {
  const std::map<size_t, std::string> files = list_frame_files(folder, {".rigdelta"});
  std::vector<double> deltas(size_t(ch.vertex_count()) * 3);
  for (size_t k = first; k <= last; ++k) {
    const auto it = files.find(k);
    if (it == files.end()) throw InputError(folder, "", "frame " + std::to_string(k) + "'s rig deltas are missing");
    const std::string bytes = read_file(it->second);
    if (bytes.size() != deltas.size() * sizeof(double))
      throw InputError(it->second, "", "holds " + std::to_string(bytes.size()) + " bytes, not the " +
                                           std::to_string(deltas.size() * sizeof(double)) + " of the rig's deltas");
    std::memcpy(deltas.data(), bytes.data(), bytes.size());
    writer.set_frame(c, k - first, deltas.data());
  }
}

void remove_deltas(const std::string& folder) {
  std::error_code ec;
  for (const auto& [k, file] : list_frame_files(folder, {".rigdelta"})) fs::remove(file, ec);
}

}  // namespace

std::string assemble_rig(const std::string& folder, const Character& ch, const BakeOptions& o, size_t first,
                         size_t last) {
  RigWriter writer(ch, {clip_frames(ch, o, first, last, "")});
  read_deltas(folder, ch, first, last, 0, writer);
  const std::string path = (fs::path(folder) / (fs::path(ch.source).stem().string() + ".glb")).string();
  write_file_atomic(path, writer.finish(o.rig_storage));
  remove_deltas(folder);
  return path;
}

std::string assemble_clips_rig(const std::vector<RigClipFolder>& clips, const Character& ch) {
  if (clips.empty()) throw InternalError("assemble_clips_rig: no clip");
  RigWriter writer(ch);
  for (const RigClipFolder& c : clips) {
    const size_t index =
        writer.add_clip(clip_frames(ch, c.options, c.first, c.last, fs::path(c.folder).filename().string()));
    read_deltas(c.folder, ch, c.first, c.last, index, writer);
  }
  const fs::path parent = fs::path(clips.front().folder).parent_path();
  const std::string path = (parent / (fs::path(ch.source).stem().string() + ".glb")).string();
  write_file_atomic(path, writer.finish(clips.front().options.rig_storage));
  for (const RigClipFolder& c : clips) remove_deltas(c.folder);
  return path;
}

}  // namespace volskin
