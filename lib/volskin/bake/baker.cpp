// The Baker (set up once, run many times), the one-off bake() on it, and the
// options' checks by concern.
#include "volskin/baker.h"

#include <chrono>
#include <cmath>

#include "bake/bake_model.h"
#include "bake/frame_selection.h"
#include "bake/memory_bake.h"
#include "bake/work_limits.h"
#include "farm/frame_list_bake.h"
#include "formats/registry.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/pose.h"

namespace volskin {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void check_fps(const FrameSelection& s) {
  if (!(s.fps > 0) || !std::isfinite(s.fps) || s.fps > 10000)
    throw OptionError("fps", "must be a positive number of frames per second (at most 10000)");
}

void check_output(const BakeOptions& opt) {
  if (opt.in_memory)
    check_in_memory(opt);
  else if (opt.output_dir.empty() && (opt.format != OutputFormat::None || opt.report_path.empty()))
    throw OptionError("output_dir", "an output folder is required");
  if (!(opt.axes.scale > 0) || !std::isfinite(opt.axes.scale))
    throw OptionError("axes.scale", "must be a finite number greater than 0 (100: centimetres)");
  const FormatDescriptor& format = format_of(opt.format);
  if (format.check_options) format.check_options(opt);
}

void check_selection(const BakeOptions& opt) {
  if (opt.first_frame > opt.last_frame) throw OptionError("frames", "the first frame is after the last");
  if (std::isinf(opt.start_time) || std::isinf(opt.end_time) || opt.start_time > opt.end_time)
    throw OptionError("frames", "start and end times must be finite, the start not after the end");
  if ((opt.first_frame || opt.last_frame != SIZE_MAX) && (!std::isnan(opt.start_time) || !std::isnan(opt.end_time)))
    throw OptionError("frames", "give the frames by index or by time, not both");
  const bool selection =
      opt.first_frame || opt.last_frame != SIZE_MAX || !std::isnan(opt.start_time) || !std::isnan(opt.end_time);
  if (!opt.frames.empty()) check_frame_list(opt, selection);
  if (selection && format_of(opt.format).frames == FrameRule::WholeClip)
    throw OptionError("frames", format_of(opt.format).frames_refusal);
}

BakeOptions model_and_limits(const ModelOptions& model, const WorkLimits& limits) {
  BakeOptions o;
  static_cast<ModelOptions&>(o) = model;
  static_cast<WorkLimits&>(o) = limits;
  return o;
}

}  // namespace

void validate(const ModelOptions& model) { validate(model.correction); }

void validate(const WorkLimits& l) {
  if (l.max_frames < 1 || l.max_frames > 1000000000) throw OptionError("max_frames", "must be in [1, 1e9]");
  if (l.max_vertex_frames < 1) throw OptionError("max_vertex_frames", "must be at least 1");
  if (l.max_output_bytes < 1) throw OptionError("max_output_bytes", "must be at least 1");
  if (l.max_instancing < 1) throw OptionError("max_instancing", "must be at least 1");
  if (l.max_vertices < 1) throw OptionError("max_vertices", "must be at least 1");
}

void validate_run(const BakeOptions& opt) {
  check_fps(opt);
  check_output(opt);
  check_selection(opt);
}

void validate(const BakeOptions& opt) {
  check_fps(opt);
  validate(static_cast<const ModelOptions&>(opt));
  check_output(opt);
  validate(static_cast<const WorkLimits&>(opt));
  check_selection(opt);
}

struct Baker::Impl {
  BakeOptions options;
  BakeModel model;
  Impl(const Character& ch, const BakeOptions& o) : options(o), model(ch, o) {}
};

Baker::Baker(const Character& ch, const ModelOptions& model, const WorkLimits& limits) {
  const auto start = std::chrono::steady_clock::now();
  validate(model);
  validate(limits);
  impl_ = std::make_unique<Impl>(ch, model_and_limits(model, limits));
  impl_->model.seconds = impl_->model.set_up.seconds = seconds_since(start);
}

Baker::Baker(const Character& ch, const BakeOptions& options)
    : Baker(ch, static_cast<const ModelOptions&>(options), static_cast<const WorkLimits&>(options)) {}

Baker::~Baker() = default;

BakeSummary Baker::run(const FrameSelection& frames, const OutputOptions& output, const ProgressFn& progress) const {
  BakeOptions o = impl_->options;
  static_cast<FrameSelection&>(o) = frames;
  static_cast<OutputOptions&>(o) = output;
  if (!o.frames.empty()) {
    validate_run(o);
    return bake_frame_runs(*this, o, progress);
  }
  return bake_range(impl_->model, o, progress);
}

BakeSummary Baker::run_to_memory(const FrameSelection& frames, const FrameCallback& on_frame,
                                 const ProgressFn& progress) const {
  OutputOptions output;
  output.in_memory = true;
  output.format = OutputFormat::None;
  if (on_frame) output.make_sink = [&on_frame](const SinkSpec& spec) { return make_callback_sink(spec, on_frame); };
  return run(frames, output, progress);
}

std::unique_ptr<FrameEvaluator> Baker::make_evaluator(const Clip* clip) const {
  const BakeModel& m = impl_->model;
  EvaluatorOptions eo = m.eo;
  if (impl_->options.reference == ReferenceVolume::FirstFrame)
    eo.first_frame_volumes = m.first_frame_volumes(clip, clip ? clip->start : 0.0);
  return std::make_unique<FrameEvaluator>(m.ch, m.topo, m.corrector.get(), eo);
}

const BakeOptions& Baker::options() const { return impl_->options; }
const Character& Baker::character() const { return impl_->model.ch; }
const Topology& Baker::topology() const { return impl_->model.topo; }
const BakeSummary& Baker::set_up() const { return impl_->model.set_up; }

void check_bake(const Character& ch, const BakeOptions& options) {
  validate(options);
  if (options.frames.empty()) {
    prepare_run(ch, options);
    return;
  }
  const Clip* clip = find_clip(ch, options.animation);
  check_frames_in_grid(ch, clip, options.frames, sample_times(ch, clip, options).size());
}

BakeSummary bake(const Character& ch, const BakeOptions& opt, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!opt.frames.empty()) return bake_frame_list(ch, opt, progress);
  check_bake(ch, opt);  // what the counts refuse, before the set-up
  const Baker baker(ch, opt);
  BakeSummary summary = baker.run(opt, opt, progress);
  summary.seconds = seconds_since(start);
  return summary;
}

}  // namespace volskin
