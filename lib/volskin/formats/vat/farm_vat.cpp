// VAT bakes on a farm: the textures and vat.json are made from every frame,
// so each task quantizes its frames as the VAT sink does (the same report
// rows), writes them (frame_NNNN.vatframe) and the errors that quantization
// measured; the merge feeds the frames, in order, to the VAT sink a
// one-machine bake uses, told those errors: the same bytes.
#include "formats/vat/farm_vat.h"

#include <cfloat>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "bake/frame_selection.h"
#include "bake/work_limits.h"
#include "core/file_util.h"
#include "formats/frame_file_sink.h"
#include "formats/vat/vat_sink.h"
#include "output/axes_sink.h"
#include "output/bake_folder.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/pose.h"
#include "volskin/topology.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

// The errors file: the three statistics as doubles, in memory order.
void write_errors(const std::string& path, const VatErrorStats& e) {
  const double v[3] = {e.max_texel_error, e.texel_error_bound, e.max_decoded_error};
  write_file_atomic(path, std::string(reinterpret_cast<const char*>(v), sizeof v));
}

class VatFrameSink : public FrameFileSink {
public:
  explicit VatFrameSink(const SinkSpec& spec)
      : FrameFileSink(spec, kVatFrameExtension), vertices_(spec.character->vertex_count()),
        normals_(spec.vat.normals),
        encoder_(make_vat_sink_layout(spec), spec.character->rest_positions.data(), spec.vat.encoding,
                 spec.vat.precision) {}
  SinkNeeds needs() const override { return {.normals = normals_, .quantized_positions = true}; }
  void quantize(double* positions) const override {
    VatErrorStats frame;
    encoder_.reconstruct(positions, positions, frame);
    std::lock_guard<std::mutex> lock(mutex_);
    errors_.merge(frame);
  }
  void write(const FrameView& f, std::string& scratch) override {
    const size_t n = size_t(vertices_) * 3 * sizeof(double);
    scratch.assign(reinterpret_cast<const char*>(f.positions), n);
    if (normals_) scratch.append(reinterpret_cast<const char*>(f.normals), n);
    write_frame_file(f.index, scratch);
  }
  void finish() override { write_errors((fs::path(dir()) / kVatErrorsFileName).string(), errors_); }
  uint64_t estimated_bytes(size_t frames) const override { return uint64_t(frames) * vertices_ * (normals_ ? 48 : 24); }

private:
  uint32_t vertices_;
  bool normals_;
  VatEncoder encoder_;
  mutable std::mutex mutex_;
  mutable VatErrorStats errors_;
};

std::string read_sized(const std::string& path, size_t size, const char* what) {
  const std::string bytes = read_file(path);
  if (bytes.size() != size)
    throw InputError(path, "", "holds " + std::to_string(bytes.size()) + " bytes, not the " + std::to_string(size) +
                                   " of " + what);
  return bytes;
}

VatErrorStats read_errors(const std::string& path) {
  double e[3];
  std::memcpy(e, read_sized(path, sizeof e, "a chunk's VAT errors").data(), sizeof e);
  for (double v : e)
    if (!(v >= 0 && v <= FLT_MAX)) throw InputError(path, "", "holds an error that is not a finite number: a damaged chunk");
  return {e[0], e[1], e[2]};
}

}  // namespace

std::unique_ptr<FrameSink> make_vat_frame_sink(const SinkSpec& spec) { return std::make_unique<VatFrameSink>(spec); }

void gather_vat_errors(const std::string& folder) {
  VatErrorStats all;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(folder) / kChunksFolderName, ec)) {
    if (std::error_code is; !e.is_directory(is) || e.path().filename().string()[0] == '.') continue;
    const fs::path file = e.path() / kVatErrorsFileName;
    if (!fs::exists(file, ec))
      throw InputError(file.string(), "", "missing: not a chunk of a vat task (plan and bake the tasks again)");
    all.merge(read_errors(file.string()));
  }
  write_errors((fs::path(folder) / kVatErrorsFileName).string(), all);
}

bool has_vat_frames(const std::string& folder) {
  std::error_code ec;
  return fs::is_regular_file(fs::path(folder) / kVatErrorsFileName, ec);
}

void assemble_vat(const std::string& folder, const Character& ch, const BakeOptions& o) {
  const Clip* clip = find_clip(ch, o.animation);
  const std::vector<double> grid = sample_times(ch, clip, o);
  const Topology topo = build_topology(ch, {.close_holes = o.close_holes});
  // The tasks wrote their frames in o.axes (make_sink_in_axes): the rest pose follows.
  const Character mapped = character_in_axes(ch, o.axes);
  SinkSpec spec;
  spec.format = OutputFormat::Vat, spec.output_dir = folder, spec.character = &mapped, spec.times = grid;
  spec.clip = clip ? int(clip - ch.clips.data()) : -1;
  spec.vat = o.vat, spec.topology = &topo, spec.fps = o.fps;
  const std::string errors = (fs::path(folder) / kVatErrorsFileName).string();
  const std::unique_ptr<FrameSink> sink = make_vat_sink(spec, read_errors(errors));
  const std::map<size_t, std::string> files = list_frame_files(folder, {".vatframe"});
  const size_t n = size_t(ch.vertex_count()) * 3;
  std::vector<double> data(n * (o.vat.normals ? 2 : 1));
  std::string scratch;
  for (size_t k = 0; k < grid.size(); ++k) {
    const auto it = files.find(k);
    if (it == files.end()) throw InputError(folder, "", "frame " + std::to_string(k) + "'s VAT data is missing");
    std::memcpy(data.data(), read_sized(it->second, data.size() * sizeof(double), "a frame's VAT data").data(),
                data.size() * sizeof(double));
    FrameView f;
    f.index = k, f.time = grid[k], f.positions = data.data(), f.normals = o.vat.normals ? data.data() + n : nullptr;
    sink->write(f, scratch);
  }
  sink->finish();
  std::error_code ec;
  for (const auto& [k, file] : files) fs::remove(file, ec);
  fs::remove(errors, ec);  // last: the folder is finished
}

}  // namespace volskin
