#include "farm/chunk_frames.h"

#include <cfloat>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include "core/file_util.h"
#include "formats/frame_files.h"
#include "formats/registry.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

constexpr const char* kDamaged = " (a damaged chunk: bake its task again, then merge)";

// The frame's size as compared across frames: vertices of a mesh, bytes of raw data.
uint64_t checked_frame(const std::string& path) {
  if (fs::is_symlink(path)) throw InputError(path, "", "is a symbolic link, not a frame a task wrote");
  // A format's frame file (a mesh), else a farm part: raw doubles.
  const FormatDescriptor* format = frame_file_format(path);
  if (format && format->read_frame) {
    const ObjMesh mesh = read_frame(path);
    for (double v : mesh.positions)
      if (!std::isfinite(v)) throw InputError(path, "", std::string("holds a position that is not finite") + kDamaged);
    return mesh.positions.size() / 3;
  }
  const std::string bytes = read_file(path);
  if (bytes.empty() || bytes.size() % sizeof(double) != 0)
    throw InputError(path, "", "holds " + std::to_string(bytes.size()) + " bytes, not whole doubles" + kDamaged);
  for (size_t i = 0; i < bytes.size(); i += sizeof(double)) {
    double v;
    std::memcpy(&v, bytes.data() + i, sizeof v);
    if (!std::isfinite(v) || std::abs(v) > FLT_MAX)
      throw InputError(path, "byte " + std::to_string(i), "holds a value that is not a finite float" + std::string(kDamaged));
  }
  return bytes.size();
}

}  // namespace

void check_chunk_frames(const std::map<size_t, std::string>& files) {
  if (files.empty()) return;
  const std::string& first = files.begin()->second;
  const std::string ext = fs::path(first).extension().string();
  const uint64_t size = checked_frame(first);
  for (const auto& [k, path] : files) {
    if (fs::path(path).extension() != ext)
      throw InputError(path, "", "is not a " + ext + " frame as " + first + " is: chunks of two formats");
    if (&path != &first && checked_frame(path) != size)
      throw InputError(path, "", "its size is not that of " + first + ": frames of two versions of the input" + kDamaged);
  }
}

}  // namespace volskin
