#include "formats/rig/rig_frames.h"

#include <algorithm>
#include <filesystem>

#include "core/strings.h"
#include "formats/frame_files.h"
#include "formats/rig/rig_replay.h"
#include "gltf/document.h"
#include "gltf/reader.h"
#include "output/frame_reader.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

class RigFrames : public FrameSource {
public:
  RigFrames(std::unique_ptr<RigReplay> rig, std::string viewer_file)
      : rig_(std::move(rig)), viewer_file_(std::move(viewer_file)) {}
  std::vector<size_t> frames() const override {
    std::vector<size_t> ks;
    for (const auto& [k, t] : rig_->frames()) ks.push_back(k);
    return ks;
  }
  ObjMesh read(size_t k) const override { return rig_->frame(k); }
  std::string describe() const override { return "rig replayed, " + rig_->origin(); }
  std::string viewer_file() const override { return viewer_file_; }

private:
  std::unique_ptr<RigReplay> rig_;
  std::string viewer_file_;
};

}  // namespace

std::vector<std::string> rig_files(const std::string& dir) {
  std::vector<std::string> glbs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) != 0 && name[0] != '.' && (ends_with(name, ".glb") || ends_with(name, ".gltf")))
      glbs.push_back(e.path().string());
  }
  if (ec) throw InputError(dir, "", "cannot read folder: " + ec.message());
  std::sort(glbs.begin(), glbs.end());
  return glbs;
}

std::unique_ptr<FrameSource> open_gltf_frames(const std::string& path, const Side& side,
                                              const std::string& clip_folder) {
  const std::shared_ptr<GltfDocument> doc = read_gltf_document(path);
  if (doc->skin_count() == 0) return open_frame_file(path, side);
  std::map<size_t, double> times;
  for (const auto& [k, r] : side.report) times[k] = r.time;
  // The viewer plays a rig of one clip; a clip folder's rig holds several.
  return std::make_unique<RigFrames>(std::make_unique<RigReplay>(*doc, side.has_report ? &times : nullptr, clip_folder),
                                     clip_folder.empty() ? path : "");
}

std::unique_ptr<FrameSource> open_gltf_file(const std::string& path, const Side& side) {
  return open_gltf_frames(path, side);
}

std::unique_ptr<FrameSource> open_rig_folder(const std::string& dir, const Side& side) {
  const std::vector<std::string> rigs = rig_files(dir);
  if (rigs.size() > 1)
    throw InputError(dir, "",
                     "holds " + std::to_string(rigs.size()) + " .glb/.gltf files (" +
                         fs::path(rigs[0]).filename().string() + ", " + fs::path(rigs[1]).filename().string() +
                         "...): which is the rig?");
  if (rigs.empty()) return nullptr;
  require_regular_file(rigs[0]);
  return open_gltf_frames(rigs[0], side);
}

}  // namespace volskin
