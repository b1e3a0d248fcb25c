#include "formats/pc2mdd/point_cache_sink.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "core/file_util.h"
#include "core/float_format.h"
#include "output/glb_sequence.h"
#include "output/obj_materials.h"
#include "formats/pc2mdd/point_cache_format.h"
#include "formats/pc2mdd/point_cache_mesh.h"
#include "volskin/character.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

class PointCacheSink : public FrameSink {
public:
  explicit PointCacheSink(const SinkSpec& spec);
  ~PointCacheSink() override { drop(); }
  SinkNeeds needs() const override { return {.quantized_positions = true}; }
  void quantize(double* p) const override { round_to_float32(p, size_t(ch_.vertex_count()) * 3, p); }
  void write(const FrameView& f, std::string& scratch) override;
  void finish() override;
  void discard_from(size_t) override { drop(); }  // a cache is one file: none is left
  uint64_t estimated_bytes(size_t frames) const override {
    // mesh.obj: ~60 bytes a vertex (v, vt), ~30 a face.
    uint64_t bytes = header_.size() + uint64_t(frames) * point_cache_frame_bytes(uint32_t(vertices_.size()));
    bytes += uint64_t(vertices_.size()) * 60 + uint64_t(ch_.triangle_count()) * 30;
    for (const ObjFile& f : materials_.files) bytes += f.bytes.size();
    return bytes;
  }
  std::string output() const override { return path_; }
  std::vector<std::string> warnings() const override { return warnings_; }

private:
  void open_temporary();  // once, at the first write (the bake holds the folder then)
  void drop();            // closes and removes the temporary file
  [[noreturn]] void fail(const char* what) const {
    throw OutputError(path_ + ": cannot " + what + ": " + std::strerror(errno ? errno : EIO));
  }

  const Character& ch_;
  PointCacheKind kind_;
  std::string dir_, path_, tmp_, header_, mesh_header_;
  size_t first_, frames_;
  std::vector<uint32_t> vertices_;
  std::vector<std::string> warnings_;  // before materials_: filled while they are made
  ObjMaterials materials_;
  std::once_flag opened_;
  int fd_ = -1;
};

PointCacheSink::PointCacheSink(const SinkSpec& spec)
    : ch_(*spec.character), kind_(spec.format == OutputFormat::Mdd ? PointCacheKind::Mdd : PointCacheKind::Pc2),
      dir_(spec.output_dir), first_(spec.first_frame), frames_(spec.times.size()), vertices_(point_cache_vertices(ch_)),
      materials_(make_obj_materials(ch_, warnings_)) {
  const char* name = kind_ == PointCacheKind::Mdd ? kMddFileName : kPc2FileName;
  path_ = (std::filesystem::path(dir_) / name).string();
  tmp_ = (std::filesystem::path(dir_) / ("." + std::string(name) + ".tmp" + std::to_string(::getpid()))).string();
  if (vertices_.empty()) throw InputError(ch_.source, "meshes", "no triangles: a point cache needs a mesh to apply to");
  header_ = point_cache_header(kind_, uint32_t(vertices_.size()), spec.times, first_);
  mesh_header_ = "# volskin point-cache mesh: " + std::to_string(vertices_.size()) +
                 " vertices = the cache's points, rest pose, up " + (spec.axes.z_up ? "z" : "y") + ", scale ";
  append_double(mesh_header_, spec.axes.scale);
  mesh_header_ += "\n";
}

void PointCacheSink::open_temporary() {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("write");
  if (::pwrite(fd_, header_.data(), header_.size(), 0) != ssize_t(header_.size())) fail("write");
}

void PointCacheSink::write(const FrameView& f, std::string& scratch) {
  if (f.index < first_ || f.index - first_ >= frames_)
    throw InternalError("PointCacheSink::write: frame " + std::to_string(f.index) + " out of range");
  std::call_once(opened_, [this] { open_temporary(); });
  if (fd_ < 0) fail("write");  // the open failed on another thread
  encode_point_cache_frame(kind_, f.positions, vertices_, scratch);
  const uint64_t at = header_.size() + (f.index - first_) * uint64_t(scratch.size());
  for (size_t done = 0; done < scratch.size();) {
    const ssize_t n = ::pwrite(fd_, scratch.data() + done, scratch.size() - done, off_t(at + done));
    if (n <= 0) fail("write");
    done += size_t(n);
  }
}

void PointCacheSink::finish() {
  std::call_once(opened_, [this] { open_temporary(); });  // no frames were written
  if (fd_ < 0) fail("write");
  write_obj_material_files(materials_, dir_);
  write_file_atomic((std::filesystem::path(dir_) / kPointCacheMeshFileName).string(),
                    point_cache_mesh_obj(ch_, vertices_, materials_, mesh_header_));
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    std::remove(tmp_.c_str());
    fail("write");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    fail("write");
  }
}

void PointCacheSink::drop() {
  if (fd_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  std::remove(tmp_.c_str());
}

}  // namespace

std::unique_ptr<FrameSink> make_point_cache_sink(const SinkSpec& spec) {
  if (spec.format != OutputFormat::Pc2 && spec.format != OutputFormat::Mdd)
    throw InternalError("make_point_cache_sink: the format is not a point cache");
  return std::make_unique<PointCacheSink>(spec);
}

}  // namespace volskin
