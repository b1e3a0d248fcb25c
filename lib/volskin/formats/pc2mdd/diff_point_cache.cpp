#include "formats/pc2mdd/diff_point_cache.h"

#include <algorithm>
#include <filesystem>

#include "core/file_util.h"
#include "formats/pc2mdd/point_cache_format.h"
#include "formats/pc2mdd/point_cache_sink.h"
#include "volskin/errors.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

class PointCacheFrames : public FrameSource {
public:
  PointCacheFrames(PointCache cache, ObjMesh mesh, std::vector<size_t> ks, std::string kind)
      : cache_(std::move(cache)), mesh_(std::move(mesh)), ks_(std::move(ks)), kind_(std::move(kind)) {}
  std::vector<size_t> frames() const override { return ks_; }
  ObjMesh read(size_t k) const override {
    const size_t i = size_t(std::lower_bound(ks_.begin(), ks_.end(), k) - ks_.begin());
    if (i == ks_.size() || ks_[i] != k) throw InternalError("PointCacheFrames::read: no frame " + std::to_string(k));
    ObjMesh m;
    m.triangles = mesh_.triangles;
    m.positions.assign(cache_.frames[i].begin(), cache_.frames[i].end());
    return m;
  }
  std::string describe() const override { return kind_ + " point cache"; }

private:
  PointCache cache_;
  ObjMesh mesh_;
  std::vector<size_t> ks_;
  std::string kind_;
};

bool entry_exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

}  // namespace

std::unique_ptr<FrameSource> open_point_cache(const std::string& dir, const std::map<size_t, FrameRow>& report) {
  const fs::path pc2 = fs::path(dir) / kPc2FileName, mdd = fs::path(dir) / kMddFileName;
  if (!entry_exists(pc2) && !entry_exists(mdd)) return nullptr;
  if (entry_exists(pc2) && entry_exists(mdd))
    throw InputError(dir, "", "holds both mesh.pc2 and mesh.mdd: two bakes in one folder");
  const bool is_pc2 = entry_exists(pc2);
  const std::string path = (is_pc2 ? pc2 : mdd).string();
  const PointCache cache = parse_point_cache(is_pc2 ? PointCacheKind::Pc2 : PointCacheKind::Mdd, read_file(path), path);
  ObjMesh mesh = read_obj((fs::path(dir) / kPointCacheMeshFileName).string());
  if (mesh.positions.size() != size_t(cache.points) * 3)
    throw InputError(path, "",
                     "has " + std::to_string(cache.points) + " points, mesh.obj " +
                         std::to_string(mesh.positions.size() / 3) + " vertices");
  std::vector<size_t> ks;
  const size_t first = is_pc2 && cache.start_frame >= 0 ? size_t(cache.start_frame) : 0;
  for (size_t i = 0; i < cache.frames.size(); ++i) ks.push_back(first + i);
  if (!is_pc2 && report.size() == cache.frames.size()) {
    ks.clear();
    for (const auto& [k, row] : report) ks.push_back(k);
  }
  return std::make_unique<PointCacheFrames>(cache, std::move(mesh), std::move(ks), is_pc2 ? "PC2" : "MDD");
}

}  // namespace volskin
