#include "volskin/bake.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "bake/bake_estimate.h"
#include "bake/bake_model.h"
#include "bake/bake_warnings.h"
#include "bake/frame_pool.h"
#include "bake/frame_selection.h"
#include "bake/memory_bake.h"
#include "bake/quality.h"
#include "bake/work_limits.h"
#include "core/file_util.h"
#include "core/float_format.h"
#include "bake/output_guard.h"
#include "formats/registry.h"
#include "output/axes_sink.h"
#include "output/bake_folder.h"
#include "rig/skinner.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/frame_evaluator.h"

namespace volskin {
namespace {

// Frame k's results gathered from the workers, in frame order.
struct FrameResults {
  std::vector<char> written;             // frame k is complete in the sink
  std::vector<FrameRow> rows;
  std::vector<ComponentRow> components;  // k * closed + i, only with a component report
  std::vector<CorrectionSkip> skips;     // k * closed + i
  std::vector<double> exact_seconds;     // per frame: time in its exact volume
  std::atomic<size_t> damped{0};
  unsigned threads = 1;
};

// What every frame shares.
struct FrameSetup {
  const Character& ch;
  const Topology& topo;
  const VolumeCorrector* corrector;
  const EvaluatorOptions& eo;
  const Clip* clip;
  const std::vector<double>& times;  // of the frames baked
  size_t first_frame;                // grid index of times[0]
  FrameSink& sink;
  const BakeOptions& opt;
  const QualityMeter* quality;  // null: no shape measures
  double time_before = NAN;     // the grid time before times[0] (NaN: none), for the pop of a chunk's first frame
};

// A worker's shape measures: u of frame k against u of frame k - 1, which a
// second evaluator recomputes (frames run in any order on any thread).
struct QualityJob {
  const FrameSetup& s;
  FrameEvaluator previous;
  QualityMeter::Workspace now, before;

  explicit QualityJob(const FrameSetup& setup, const EvaluatorOptions& eo)
      : s(setup), previous(setup.ch, setup.topo, setup.corrector, eo), now(setup.quality->make_workspace()),
        before(setup.quality->make_workspace()) {}

  void measure(size_t k, const FrameEvaluator& eval, QualityRow& row) {
    const bool has_previous = k > 0 || !std::isnan(s.time_before);
    if (has_previous) {
      FrameRow r;
      previous.evaluate(s.clip, k > 0 ? s.times[k - 1] : s.time_before, r);
      s.quality->displacement(previous.lbs_positions().data(), previous.positions().data(), before);
    }
    s.quality->measure(eval.pose(), eval.lbs_positions().data(), eval.base_positions().data(), eval.positions().data(),
                       has_previous ? &before.u : nullptr, now, row);
  }
};

// Every frame on the worker threads: evaluate, keep its rows, hand it to the sink.
void run_all_frames(const FrameSetup& s, const ProgressFn& progress, FrameResults& out) {
  const size_t nc = s.topo.closed_components.size(), frames = s.times.size();
  out.written.assign(frames, 0);
  out.rows.resize(frames);
  out.components.resize(s.opt.component_report_path.empty() ? 0 : frames * nc);
  out.skips.assign(frames * nc, CorrectionSkip::None);
  out.exact_seconds.assign(frames, 0.0);
  const SinkNeeds needs = s.sink.needs();
  auto make_job = [&]() -> FrameJob {
    EvaluatorOptions eo = s.eo;
    eo.keep_lbs = eo.keep_base = s.quality != nullptr;
    auto eval = std::make_shared<FrameEvaluator>(s.ch, s.topo, s.corrector, eo);
    auto buffer = std::make_shared<std::string>();
    std::shared_ptr<QualityJob> quality;
    if (s.quality) {
      eo.oracle = eo.bind_deltas = false;
      quality = std::make_shared<QualityJob>(s, eo);
    }
    return [&, eval, buffer, quality](size_t k) {
      FrameRow& row = out.rows[k];
      row.frame = s.first_frame + k;
      const double exact_before = eval->exact_seconds();
      try {
        eval->evaluate(s.clip, s.times[k], row);
      } catch (const InputError& e) {
        throw InputError(e.file(), e.field(), "frame " + std::to_string(s.first_frame + k) + ": " + e.problem());
      }
      out.exact_seconds[k] = eval->exact_seconds() - exact_before;
      if (quality) {
        quality->measure(k, *eval, row.quality);
        row.has_quality = true;
      }
      for (size_t i = 0; i < nc; ++i) {
        out.skips[k * nc + i] = eval->components()[i].skip;
        if (!out.components.empty()) out.components[k * nc + i] = eval->components()[i];
      }
      FrameView view{s.first_frame + k, s.times[k], eval->positions().data(), nullptr, nullptr};
      if (needs.normals) view.normals = eval->normals().data();
      if (needs.bind_deltas) view.bind_deltas = eval->bind_deltas().data();
      try {
        s.sink.write(view, *buffer);
      } catch (const InputError& e) {
        throw InputError(e.file(), e.field(), "frame " + std::to_string(s.first_frame + k) + ": " + e.problem());
      }
      out.written[k] = 1;
      out.damped += eval->damped_deltas();
    };
  };
  unsigned threads = s.opt.threads ? s.opt.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<size_t>(threads, frames));
  out.threads = threads;
  // A sink that writes in frame order buffers what runs ahead: at most 2 frames a thread.
  run_frames(
      frames, threads, make_job, s.opt.cancel,
      [&](size_t done) {
        if (progress) progress(done, frames);
      },
      needs.in_order ? 2 * size_t(threads) : 0);
}

std::string mismatch(size_t frame, const char* what, double fast, double cgal) {
  std::string m = "internal error: exact check of frame " + std::to_string(frame) + ": the fast exact volume" +
                  what + " is ";
  append_double(m, fast);
  m += ", CGAL's is ";
  append_double(m, cgal);
  return m + " (they must be the same double); please report this with the input file";
}

// ExactCheck::Fast, after the frames: the check frames evaluated again (the
// same doubles: frames are deterministic) with CGAL as the oracle, on the
// worker threads. Its doubles must be the fast path's, bit for bit.
double cgal_check(const FrameSetup& s, FrameResults& out, std::vector<size_t>& checked) {
  const auto start = std::chrono::steady_clock::now();
  checked = frames_to_check(out.rows);
  if (checked.empty()) return 0;
  EvaluatorOptions eo = s.eo;
  eo.oracle = eo.cgal = true;
  eo.bind_deltas = false;
  const size_t nc = s.topo.closed_components.size();
  auto make_job = [&]() -> FrameJob {
    auto eval = std::make_shared<FrameEvaluator>(s.ch, s.topo, s.corrector, eo);
    return [&, eval](size_t i) {
      const size_t k = checked[i];
      FrameRow row;
      eval->evaluate(s.clip, s.times[k], row);
      if (row.exact_volume != out.rows[k].exact_volume)
        throw InternalError(mismatch(s.first_frame + k, "", out.rows[k].exact_volume, row.exact_volume));
      for (size_t c = 0; c < nc && !out.components.empty(); ++c)
        if (const double fast = out.components[k * nc + c].exact, cgal = eval->components()[c].exact; fast != cgal)
          throw InternalError(
              mismatch(s.first_frame + k, (" of " + s.topo.components[s.topo.closed_components[c]].label).c_str(), fast, cgal));
      out.rows[k].exact_method = ExactMethod::FastCgal;
    };
  };
  run_frames(checked.size(), unsigned(std::min<size_t>(out.threads, checked.size())), make_job, s.opt.cancel, {});
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// How much of the character the correction can reach: its closed parts.
void summarise(const std::vector<FrameRow>& rows, BakeSummary& s) {
  for (const FrameRow& r : rows) {
    s.measured_frames += !std::isnan(r.skinned_drift);
    s.drift_defined |= !std::isnan(r.skinned_drift);
    if (!std::isnan(r.skinned_drift)) s.max_abs_skinned_drift = std::max(s.max_abs_skinned_drift, std::abs(r.skinned_drift));
    if (!std::isnan(r.corrected_drift)) s.max_abs_drift = std::max(s.max_abs_drift, std::abs(r.corrected_drift));
    if (!std::isnan(r.exact_drift)) s.max_abs_exact_drift = std::max(s.max_abs_exact_drift, std::abs(r.exact_drift));
    if (!std::isnan(r.lbs_drift)) s.max_abs_lbs_drift = std::max(std::isnan(s.max_abs_lbs_drift) ? 0 : s.max_abs_lbs_drift, std::abs(r.lbs_drift));
  }
}

// The frames, and after a failure the frame files cut back to a prefix of
// complete frames (threads finish out of order: frame 7 may fail after 8 was
// written); after bad input found in a frame, none are kept.
void run_and_clean_up(const FrameSetup& s, const ProgressFn& progress, FrameResults& out) {
  try {
    run_all_frames(s, progress, out);
  } catch (const InputError&) {
    s.sink.discard_from(0);
    throw;
  } catch (...) {
    size_t prefix = 0;
    while (prefix < out.written.size() && out.written[prefix]) ++prefix;
    s.sink.discard_from(prefix);
    throw;
  }
}

// The sink's description of the bake: the frames baked, where they sit in
// the clip's grid, and what the formats need.
SinkSpec sink_spec(const Character& ch, const BakeOptions& opt, const Topology& topo, const Clip* clip,
                   const std::vector<double>& grid, const FrameRange& range) {
  SinkSpec spec{opt.format, opt.output_dir, &ch,
                std::vector<double>(grid.begin() + long(range.first), grid.begin() + long(range.last) + 1),
                clip ? int(clip - ch.clips.data()) : -1, opt.rig_storage};
  spec.first_frame = range.first;
  spec.time_before = range.first > 0 ? grid[range.first - 1] : NAN;
  spec.time_after = range.last + 1 < grid.size() ? grid[range.last + 1] : NAN;
  spec.rig_baked_clip_only = opt.rig_baked_clip_only;
  spec.embed_images = opt.embed_images;
  spec.vat = opt.vat;
  spec.topology = &topo;
  spec.fps = opt.fps;
  spec.axes = opt.axes;
  return spec;
}

// The exact check's time, and with ExactCheck::Fast CGAL's check of the first,
// last and worst frames (named by grid index, as the files).
void exact_check(const FrameSetup& s, FrameResults& out, BakeSummary& summary) {
  for (double t : out.exact_seconds) summary.exact_seconds += t / out.threads;
  if (s.opt.exact_check != ExactCheck::Fast || s.topo.closed_components.empty()) return;
  summary.cgal_check_seconds = cgal_check(s, out, summary.cgal_checked_frames);
  summary.exact_seconds += summary.cgal_check_seconds;
  for (size_t& k : summary.cgal_checked_frames) k += s.first_frame;
}

// The frames' notes, the summary's maxima, volume.csv and the component report.
void write_reports(const FrameSetup& s, FrameResults& out, BakeSummary& summary) {
  add_skip_warnings(s.topo, out.skips, s.times.size(), s.first_frame, summary.warnings);
  summarise(out.rows, summary);
  if (!s.opt.in_memory) write_file_atomic(summary.report_path, format_report(out.rows));
  if (!s.opt.component_report_path.empty())
    write_file_atomic(s.opt.component_report_path,
                      format_component_report(s.times, s.topo, out.components, s.first_frame));
  summary.rows = std::move(out.rows);
}

// The bake's sink (checked against the output limit before anything is
// written), its rest-time warnings in the summary, and what it asks of the
// frames in `eo`.
std::unique_ptr<FrameSink> open_sink(const Character& ch, const BakeOptions& opt, const SinkSpec& spec,
                                     EvaluatorOptions& eo, BakeSummary& summary) {
  std::unique_ptr<FrameSink> sink = make_sink_in_axes(spec, opt.make_sink);
  check_output_limit(ch, *sink, opt, spec.times.size());
  for (const std::string& w : sink->warnings()) summary.warnings.push_back(w);
  FrameSink* s = sink.get();
  if (sink->needs().quantized_positions) eo.quantize = [s](double* p) { s->quantize(p); };
  eo.bind_deltas = sink->needs().bind_deltas;
  return sink;
}

}  // namespace

RunFrames prepare_run(const Character& ch, const BakeOptions& opt) {
  if (format_of(opt.format).needs_document && !ch.document)
    throw InternalError("bake: " + format_names([](const FormatDescriptor& d) { return d.needs_document; }, "and") +
                        " output need the character's input document (load_character)");
  check_cancel(opt);
  RunFrames run;
  run.clip = find_clip(ch, opt.animation);
  // The clip's grid (refused beyond max_frames before it is allocated), then
  // the frames selected from it.
  run.grid = sample_times(ch, run.clip, opt);
  run.range = select_frames(opt, run.grid);
  check_work_limits(ch, opt, run.range.last + 1 - run.range.first);
  return run;
}

BakeSummary bake_range(const BakeModel& model, const BakeOptions& opt, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Character& ch = model.ch;
  validate_run(opt);
  const RunFrames run = prepare_run(ch, opt);
  const Clip* clip = run.clip;
  const std::vector<double>& grid = run.grid;
  const FrameRange range = run.range;
  BakeSummary summary = model.set_up;
  summary.clip_name = clip ? clip_label(ch, size_t(clip - ch.clips.data())) : "";
  summary.frames = range.last + 1 - range.first;
  summary.first_frame = range.first;
  if (!clip)
    summary.warnings.insert(summary.warnings.begin(), "the file has no animation: baking the rest pose (one frame)");
  const Topology& topo = model.topo;
  const VolumeCorrector* corrector = model.corrector.get();
  EvaluatorOptions eo = model.eo;
  if (opt.reference == ReferenceVolume::FirstFrame)
    eo.first_frame_volumes = model.first_frame_volumes(clip, grid.front());

  // The sink only keeps the folder's name until it writes: made first, so that
  // its size estimate is checked before the folder is touched.
  const SinkSpec spec = sink_spec(ch, opt, topo, clip, grid, range);
  const std::unique_ptr<FrameSink> sink = open_sink(ch, opt, spec, eo, summary);
  const std::vector<double>& times = spec.times;
  const size_t setup_warnings = sink->warnings().size();
  summary.early_warnings = summary.warnings.size();
  const double so_far = model.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.estimate = estimate_bake_cost({ch, topo, corrector, eo, clip, times, *sink, opt, so_far});
  check_cancel(opt);
  // Held until the report is written: a second bake into the folder is refused.
  const std::vector<std::string> inputs = input_files(ch);
  check_outputs_not_inputs(ch, opt, inputs);
  if (opt.dry_run) return summary;
  const std::unique_ptr<OutputDirLock> lock =
      opt.output_dir.empty() ? nullptr : prepare_output_dir(opt.output_dir, opt.force, inputs);
  summary.report_path = opt.in_memory ? ""
                        : opt.report_path.empty()
                            ? (std::filesystem::path(opt.output_dir) / kReportFileName).string()
                            : opt.report_path;
  if (opt.on_start) opt.on_start(summary);

  FrameResults out;
  std::unique_ptr<QualityMeter> quality;
  if (opt.quality) quality = std::make_unique<QualityMeter>(ch, topo);
  const FrameSetup setup{ch,     topo,  corrector, eo, clip, times, range.first, *sink, opt, quality.get(),
                         spec.time_before};
  run_and_clean_up(setup, progress, out);
  exact_check(setup, out, summary);
  if (out.damped) summary.warnings.push_back(damped_warning(out.damped));
  sink->finish();
  summary.output = sink->output();
  const std::vector<std::string> sink_warnings = sink->warnings();  // and those the frames raised
  summary.warnings.insert(summary.warnings.end(), sink_warnings.begin() + ptrdiff_t(setup_warnings), sink_warnings.end());

  write_reports(setup, out, summary);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace volskin
