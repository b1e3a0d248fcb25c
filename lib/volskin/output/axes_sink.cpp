#include "output/axes_sink.h"

#include <algorithm>
#include <vector>

namespace volskin {

void to_output_axes(const OutputAxes& axes, double* p, size_t count) {
  for (size_t i = 0; i < count; ++i, p += 3) {
    if (axes.z_up) {
      const double y = p[1];
      p[1] = 0.0 - p[2], p[2] = y;  // 0 - z: no -0 in the files
    }
    if (axes.scale != 1) p[0] *= axes.scale, p[1] *= axes.scale, p[2] *= axes.scale;
  }
}

void from_output_axes(const OutputAxes& axes, double* p, size_t count) {
  for (size_t i = 0; i < count; ++i, p += 3) {
    if (axes.scale != 1) p[0] /= axes.scale, p[1] /= axes.scale, p[2] /= axes.scale;
    if (axes.z_up) {
      const double z = p[2];
      p[2] = -p[1], p[1] = z;
    }
  }
}

Character character_in_axes(const Character& ch, const OutputAxes& axes) {
  Character out = ch;
  to_output_axes(axes, out.rest_positions.data(), out.vertex_count());
  // Normals turn with the axes; a uniform scale leaves them unit.
  to_output_axes({axes.z_up, 1}, out.rest_normals.data(), out.rest_normals.size() / 3);
  return out;
}

namespace {

class AxesSink : public FrameSink {
public:
  AxesSink(const SinkSpec& spec, const SinkMaker& make)
      : axes_(spec.axes), ch_(character_in_axes(*spec.character, spec.axes)), vertices_(ch_.vertex_count()) {
    SinkSpec inner = spec;
    inner.character = &ch_;
    sink_ = make ? make(inner) : make_frame_sink(inner);
    needs_ = sink_->needs();
  }
  SinkNeeds needs() const override { return needs_; }
  void quantize(double* p) const override {
    to_output_axes(axes_, p, vertices_);
    sink_->quantize(p);
    quantized().assign(p, p + size_t(vertices_) * 3);
    from_output_axes(axes_, p, vertices_);
    mapped_back().assign(p, p + size_t(vertices_) * 3);
  }
  void write(const FrameView& f, std::string& scratch) override {
    // The worker's own buffers: write() runs on many threads at once.
    thread_local std::vector<double> positions, normals;
    const size_t n = size_t(vertices_) * 3;
    FrameView mapped = f;
    // The frame this worker just quantized: its output positions as the inner
    // sink's quantize() gave them (mapping back and forth again can move the
    // last bit of a double, which the file would then not hold exactly).
    if (mapped_back().size() == n && std::equal(f.positions, f.positions + n, mapped_back().begin())) {
      positions = quantized();
    } else {
      positions.assign(f.positions, f.positions + n);
      to_output_axes(axes_, positions.data(), vertices_);
    }
    mapped.positions = positions.data();
    if (f.normals) {
      normals.assign(f.normals, f.normals + n);
      to_output_axes({axes_.z_up, 1}, normals.data(), vertices_);
      mapped.normals = normals.data();
    }
    sink_->write(mapped, scratch);
  }
  void finish() override { sink_->finish(); }
  void discard_from(size_t first) override { sink_->discard_from(first); }
  uint64_t estimated_bytes(size_t frames) const override { return sink_->estimated_bytes(frames); }
  std::string output() const override { return sink_->output(); }
  std::vector<std::string> warnings() const override { return sink_->warnings(); }

private:
  static std::vector<double>& quantized() {
    thread_local std::vector<double> q;
    return q;
  }
  static std::vector<double>& mapped_back() {
    thread_local std::vector<double> q;
    return q;
  }
  OutputAxes axes_;
  Character ch_;  // before sink_, which keeps a pointer to it
  uint32_t vertices_;
  std::unique_ptr<FrameSink> sink_;
  SinkNeeds needs_;
};

}  // namespace

std::unique_ptr<FrameSink> make_axes_sink(const SinkSpec& spec, const SinkMaker& make) {
  return std::make_unique<AxesSink>(spec, make);
}

}  // namespace volskin
