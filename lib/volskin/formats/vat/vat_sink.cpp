#include "formats/vat/vat_sink.h"

#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

#include "core/file_util.h"
#include "core/float_format.h"
#include "output/bake_folder.h"
#include "output/glb_sequence.h"
#include "formats/vat/vat_layout.h"
#include "formats/vat/vat_writer.h"
#include "mesh/normals.h"
#include "volskin/character.h"
#include "volskin/errors.h"
#include "volskin/topology.h"

namespace volskin {
namespace {

std::string in_folder(const std::string& dir, const char* name) { return (std::filesystem::path(dir) / name).string(); }

VatLayout layout_for(const SinkSpec& spec) {
  const Character& ch = *spec.character;
  if (ch.vertex_count() == 0) throw InputError(ch.source, "meshes", "no vertices to bake into a vertex animation texture");
  try {
    return make_vat_layout(ch.vertex_count(), uint32_t(spec.times.size()),
                           VatLayoutOptions{spec.vat.max_width, spec.vat.power_of_two});
  } catch (const OptionError&) {
    throw;
  } catch (const InputError& e) {
    throw InputError(ch.source, e.field(), e.problem());  // the texture size follows from this file
  }
}

std::vector<float> lookup_uvs(const VatLayout& layout) {
  std::vector<float> uv(size_t(layout.vertices) * 2);
  for (uint32_t i = 0; i < layout.vertices; ++i) layout.uv(i, uv[2 * size_t(i)], uv[2 * size_t(i) + 1]);
  return uv;
}

class VatSink : public FrameSink {
public:
  VatSink(const SinkSpec& spec, const VatErrorStats& measured);
  SinkNeeds needs() const override {
    return {.normals = options_.normals, .quantized_positions = true, .in_order = true};
  }
  void quantize(double* positions) const override;
  void write(const FrameView& frame, std::string& scratch) override;
  void finish() override;
  std::string output() const override { return dir_; }
  std::vector<std::string> warnings() const override;
  // Uncompressed RGBA texels (the EXR is at most that, plus its header) and
  // the mesh. Frames are not separate files: an unfinished bake leaves none.
  uint64_t estimated_bytes(size_t) const override {
    const uint64_t texel = options_.precision == ExrPrecision::Half ? 8 : 16;
    const uint64_t texture = uint64_t(layout_.width) * layout_.height * texel;
    return texture * (options_.normals ? 2 : 1) + mesh_.size();
  }

private:
  // A frame that came before the ones ahead of it were written.
  struct Early {
    std::vector<double> positions, normals;
  };
  void write_ready();  // with write_mutex_ held

  const Character& ch_;
  const Topology& topo_;
  std::string dir_;
  size_t first_;  // grid index of the first frame baked
  VatOptions options_;
  VatClipInfo clip_;
  VatLayout layout_;
  std::vector<float> uv1_;
  GlbSequenceWriter mesh_;
  std::vector<std::string> setup_warnings_;
  std::unique_ptr<VatTextureWriter> textures_;

  mutable std::mutex stats_mutex_;
  mutable VatErrorStats errors_;  // of the reconstruction against the bake's positions

  std::mutex write_mutex_;
  std::map<size_t, Early> early_;  // by frame index
  std::vector<Early> spare_;       // buffers of written early frames, reused
  size_t next_ = 0;                // the next frame the textures take
  bool failed_ = false;            // a write threw: the bake is failing
};

const Topology& topology_of(const SinkSpec& spec) {
  if (!spec.topology) throw InternalError("make_vat_sink: the sink needs the character's topology");
  return *spec.topology;
}

VatSink::VatSink(const SinkSpec& spec, const VatErrorStats& measured)
    : ch_(*spec.character),
      topo_(topology_of(spec)),
      dir_(spec.output_dir),
      first_(spec.first_frame),
      options_(spec.vat),
      layout_(layout_for(spec)),
      uv1_(lookup_uvs(layout_)),
      mesh_(ch_, &uv1_),
      errors_(measured) {
  clip_.clip_name = spec.clip >= 0 ? ch_.clips.at(size_t(spec.clip)).name : "";
  clip_.fps = spec.fps;
  clip_.start_time = spec.times.front();
  clip_.end_time = spec.times.back();
  clip_.normals = options_.normals;
  setup_warnings_ = mesh_.warnings();
  const std::string tall = vat_height_warning(layout_, spec.fps);
  if (!tall.empty()) setup_warnings_.push_back(tall);
  textures_ = std::make_unique<VatTextureWriter>(dir_, layout_, ch_.rest_positions.data(), options_.encoding,
                                                 options_.precision, options_.normals);
}

void VatSink::quantize(double* positions) const {
  VatErrorStats frame;
  textures_->encoder().reconstruct(positions, positions, frame);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  errors_.merge(frame);
}

void VatSink::write(const FrameView& f, std::string&) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  if (failed_) return;
  // The texture's frame: frames are named by grid index, a selection starts at first_.
  const size_t index = f.index - first_;
  if (f.index < first_ || index < next_ || index >= layout_.frames || early_.count(index))
    throw InternalError("VatSink::write: frame " + std::to_string(f.index) + " again or out of range");
  try {
    if (index == next_) {
      textures_->write_frame(f.positions, f.normals);
      ++next_;
      write_ready();
      return;
    }
    Early e;
    if (!spare_.empty()) {
      e = std::move(spare_.back());
      spare_.pop_back();
    }
    const size_t n = size_t(layout_.vertices) * 3;
    e.positions.assign(f.positions, f.positions + n);
    if (f.normals) e.normals.assign(f.normals, f.normals + n);
    early_.emplace(index, std::move(e));
  } catch (...) {
    failed_ = true;
    throw;
  }
}

void VatSink::write_ready() {
  for (auto it = early_.find(next_); it != early_.end(); it = early_.find(next_)) {
    textures_->write_frame(it->second.positions.data(), options_.normals ? it->second.normals.data() : nullptr);
    spare_.push_back(std::move(it->second));
    early_.erase(it);
    ++next_;
  }
}

void VatSink::finish() {
  // mesh.glb, then the textures, then vat.json: a folder with vat.json is complete.
  std::vector<double> normals(ch_.rest_positions.size()), scratch;
  compute_vertex_normals(topo_, ch_.triangles.data(), ch_.triangle_count(), ch_.rest_positions.data(), scratch,
                         normals.data());
  std::string glb;
  mesh_.format(ch_.rest_positions.data(), normals.data(), glb);
  write_file_atomic(in_folder(dir_, kVatMeshFileName), glb);
  textures_->finish();
  write_file_atomic(in_folder(dir_, kVatDescriptionFileName), vat_json(textures_->encoder(), clip_, errors_));
}

std::vector<std::string> VatSink::warnings() const {
  std::vector<std::string> all = setup_warnings_;
  const VatEncoder& enc = textures_->encoder();
  all.insert(all.end(), enc.warnings().begin(), enc.warnings().end());
  // Encoding a reconstruction gives it back (VatEncoder::encode_positions);
  // this says so if some exotic exponent range ever broke that.
  if (enc.max_decoded_error() > 0) {
    std::string w = "the textures decode up to ";
    append_double(w, enc.max_decoded_error());
    all.push_back(w + " away from the positions the report measured");
  }
  return all;
}

}  // namespace

std::unique_ptr<FrameSink> make_vat_sink(const SinkSpec& spec) { return std::make_unique<VatSink>(spec, VatErrorStats{}); }

std::unique_ptr<FrameSink> make_vat_sink(const SinkSpec& spec, const VatErrorStats& measured) {
  return std::make_unique<VatSink>(spec, measured);
}

VatLayout make_vat_sink_layout(const SinkSpec& spec) { return layout_for(spec); }

}  // namespace volskin
