#include "formats/frame_files.h"

#include <map>

#include "formats/registry.h"
#include "output/bake_folder.h"
#include "output/frame_reader.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

class FrameFiles : public FrameSource {
public:
  explicit FrameFiles(std::map<size_t, std::string> files) : files_(std::move(files)) {}
  std::vector<size_t> frames() const override {
    std::vector<size_t> ks;
    for (const auto& [k, path] : files_) ks.push_back(k);
    return ks;
  }
  ObjMesh read(size_t k) const override { return read_frame(files_.at(k)); }
  std::string describe() const override {
    const FormatDescriptor* d = frame_file_format(files_.begin()->second);
    const std::string kind = d ? d->frame_label : "";
    return files_.size() == 1 ? kind + " frame" : kind + " frames";
  }

private:
  std::map<size_t, std::string> files_;
};

// ".obj, .glb or .gltf": the extensions read_frame reads, for its refusal.
std::string readable_extensions() {
  std::vector<std::string> exts;
  for (const FormatDescriptor* d : formats())
    for (const char* ext : {d->frame_file, d->frame_file_alias})
      if (ext && d->read_frame) exts.push_back(ext);
  std::string text;
  for (size_t i = 0; i < exts.size(); ++i) text += (i == 0 ? "" : i + 1 == exts.size() ? " or " : ", ") + exts[i];
  return text;
}

}  // namespace

ObjMesh read_frame(const std::string& path) {
  require_regular_file(path);
  const FormatDescriptor* d = frame_file_format(path);
  if (!d || !d->read_frame) throw InputError(path, "", "not a frame file (" + readable_extensions() + ")");
  ObjMesh m = d->read_frame(path);
  if (m.positions.empty()) throw InputError(path, "", "has no vertices");
  return m;
}

std::unique_ptr<FrameSource> open_frame_files(const std::string& dir, const Side&) {
  std::map<size_t, std::string> frames = list_frame_files(dir, frame_file_extensions(false));
  if (frames.empty()) return nullptr;
  return std::make_unique<FrameFiles>(std::move(frames));
}

std::unique_ptr<FrameSource> open_frame_file(const std::string& path, const Side&) {
  return std::make_unique<FrameFiles>(std::map<size_t, std::string>{{0, path}});
}

}  // namespace volskin
