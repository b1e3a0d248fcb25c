#include "bake/work_limits.h"

#include <sys/statvfs.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "volskin/errors.h"
#include "volskin/gltf.h"

namespace volskin {

namespace {

std::string count_text(double n) {
  char buf[48];
  std::snprintf(buf, sizeof buf, n < 1e15 ? "%.0f" : "%.3g", n);
  return buf;
}

std::string frames_text(size_t n) { return count_text(double(n)) + (n == 1 ? " frame" : " frames"); }

// "39012345 bytes (37.2 MiB)".
std::string bytes_text(uint64_t bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " bytes (%.3g GiB)", double(bytes) / double(uint64_t(1) << 30));
  return count_text(double(bytes)) + buf;
}

std::string fps_text(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", fps);
  return buf;
}


}  // namespace

// The frame times, refused before they are allocated when there are more than
// max_frames of them (a clip may span 1e30 s).
std::vector<double> sample_times(const Character& ch, const Clip* clip, const BakeOptions& opt) {
  const double frame_count = clip ? (clip->end - clip->start) * opt.fps + 1 : 1;
  if (!(frame_count <= double(opt.max_frames)))
    throw LimitError(ch.source, "animations", "max_frames",
                     "'" + (clip ? clip->name : std::string()) + "' at " + fps_text(opt.fps) + " fps is " +
                         count_text(frame_count) + " frames, more than volskin bakes in one go (" +
                         count_text(double(opt.max_frames)) + ")");
  return clip ? frame_times(clip->start, clip->end, opt.fps) : std::vector<double>{0.0};
}

// Work the bake would do, from counts alone: refused before any of it starts.
void check_work_limits(const Character& ch, const BakeOptions& opt, size_t frames) {
  const double vertex_frames = double(ch.vertex_count()) * double(frames);
  if (vertex_frames > double(opt.max_vertex_frames))
    throw LimitError(ch.source, "", "max_vertex_frames",
                     frames_text(frames) + " of " + count_text(ch.vertex_count()) + " vertices are " +
                         count_text(vertex_frames) + " vertex-frames, more than the limit of " +
                         count_text(double(opt.max_vertex_frames)));
  if (ch.vertex_count() > opt.max_vertices)
    throw LimitError(ch.source, "nodes", "max_vertices",
                     count_text(ch.vertex_count()) + " vertices to skin, more than the limit of " +
                         count_text(double(opt.max_vertices)));
  if (ch.file_vertex_count && ch.vertex_count() > kInstancingFloor &&
      double(ch.vertex_count()) > double(opt.max_instancing) * ch.file_vertex_count)
    throw LimitError(ch.source, "nodes", "max_instancing",
                     "its skinned nodes instance the " + count_text(ch.file_vertex_count) + " vertices the file holds " +
                         count_text(double(ch.vertex_count()) / ch.file_vertex_count) + " times over (" +
                         count_text(ch.vertex_count()) + " vertices), more than the limit of " +
                         count_text(opt.max_instancing));
}

namespace {

// Bytes free for `dir` (or the folder it will be made in), plus what --force
// would remove there; UINT64_MAX when unknown.
uint64_t space_for(const std::string& dir, bool force) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(dir, ec);
  while (!p.empty() && !fs::exists(p, ec) && p != p.parent_path()) p = p.parent_path();
  struct statvfs st;
  if (p.empty() || ::statvfs(p.c_str(), &st) != 0) return UINT64_MAX;
  uint64_t bytes = uint64_t(st.f_bavail) * uint64_t(st.f_frsize);
  if (force && fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().filename().string().rfind("frame_", 0) == 0 && e.is_regular_file(ec)) bytes += e.file_size(ec);
  return bytes;
}

}  // namespace

void check_output_limit(const Character& ch, const FrameSink& sink, const BakeOptions& opt, size_t frames) {
  const uint64_t bytes = sink.estimated_bytes(frames);
  if (bytes > opt.max_output_bytes)
    throw LimitError(ch.source, "", "max_output_bytes",
                     frames_text(frames) + " would write about " + bytes_text(bytes) + ", more than the limit of " +
                         bytes_text(opt.max_output_bytes) + "; nothing was written");
  if (bytes == 0 || opt.output_dir.empty()) return;
  const uint64_t space = space_for(opt.output_dir, opt.force);
  if (bytes > space)
    throw OutputError(opt.output_dir + ": " + frames_text(frames) + " would write about " + bytes_text(bytes) +
                      ", but its filesystem has " + bytes_text(space) + " free");
}

}  // namespace volskin
