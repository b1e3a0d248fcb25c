#include "volskin/bake.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "volskin/errors.h"
#include "volskin/exact_volume.h"
#include "volskin/file_util.h"
#include "volskin/float_format.h"
#include "volskin/normals.h"
#include "volskin/obj_writer.h"
#include "volskin/skinning.h"
#include "volskin/volume.h"

namespace volskin {

FrameEvaluator::FrameEvaluator(const Character& ch, const Topology& topo, bool oracle)
    : ch_(ch), topo_(topo), pose_(make_pose(ch)) {
  positions_.resize(size_t(ch.vertex_count()) * 3);
  normals_.resize(positions_.size());
  welded_.resize(size_t(topo.welded_count()) * 3);
  dets_.resize(size_t(ch.joint_count));
  targets_.resize(topo.closed_components.size());
  skinned_.resize(topo.closed_components.size());
  exact_.assign(topo.closed_components.size(), NAN);
  if (oracle) oracle_ = std::make_unique<ExactVolume>(topo);
}

FrameEvaluator::~FrameEvaluator() = default;

const std::vector<double>& FrameEvaluator::normals() {
  if (!normals_valid_) compute_normals(ch_, topo_, positions_.data(), normal_scratch_, normals_.data());
  normals_valid_ = true;
  return normals_;
}

void FrameEvaluator::evaluate(const Clip* clip, double time, FrameRow& row) {
  normals_valid_ = false;
  sample_clip(ch_, clip, time, pose_);
  evaluate_skeleton(ch_, pose_);
  skin_positions(ch_, pose_, positions_.data());
  gather_welded(topo_, positions_.data(), welded_.data());
  joint_determinants(ch_, pose_, dets_.data());

  row.time = time;
  row.rest_volume = row.target_volume = row.skinned_volume = 0;
  for (size_t i = 0; i < topo_.closed_components.size(); ++i) {
    const size_t ci = topo_.closed_components[i];
    const Component& c = topo_.components[ci];
    targets_[i] = target_volume(ch_, topo_, ci, dets_.data());
    skinned_[i] = signed_volume(topo_.component_triangles.data() + size_t(c.first_triangle) * 3,
                                c.triangle_count, welded_.data());
    row.rest_volume += c.rest_volume;
    row.target_volume += targets_[i];
    row.skinned_volume += skinned_[i];
  }
  // No correction yet: the written frame is the skinned frame.
  row.corrected_volume = row.skinned_volume;
  row.max_displacement = row.rms_displacement = 0;
  const bool measurable = row.target_volume != 0 && !topo_.closed_components.empty();
  row.skinned_drift = measurable ? row.skinned_volume / row.target_volume - 1 : NAN;
  row.corrected_drift = measurable ? row.corrected_volume / row.target_volume - 1 : NAN;
  if (oracle_) {
    // The written coordinates are these doubles exactly (shortest round-trip text).
    row.exact_volume = oracle_->compute(welded_.data(), exact_.data());
    row.exact_drift = measurable ? row.exact_volume / row.target_volume - 1 : NAN;
  } else {
    row.exact_volume = row.exact_drift = NAN;
  }
}

namespace {

std::string frame_name(size_t k, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame_%04zu.%s", k, ext);
  return buf;
}

}  // namespace

BakeSummary bake(const Character& ch, const BakeOptions& opt, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!(opt.fps > 0) || !std::isfinite(opt.fps) || opt.fps > 10000)
    throw InputError("", "--fps", "must be a positive number of frames per second (at most 10000)");
  const bool writes_frames = opt.format != OutputFormat::None;
  if (opt.output_dir.empty() && (writes_frames || opt.report_path.empty()))
    throw InputError("", "-o", "an output folder is required");

  BakeSummary summary;
  const Clip* clip = find_clip(ch, opt.animation);
  summary.clip_name = clip ? clip->name : "";
  const std::vector<double> times = clip ? frame_times(clip->start, clip->end, opt.fps) : std::vector<double>{0.0};
  if (times.size() > 1000000)
    throw InputError("", "--fps", std::to_string(times.size()) + " frames is more than volskin bakes in one go (1000000)");
  summary.frames = times.size();
  if (!clip) summary.warnings.push_back("the file has no animation: baking the rest pose (one frame)");

  const Topology topo = build_topology(ch);
  for (const Component& c : topo.components)
    if (!c.closed)
      summary.warnings.push_back("open component " + c.label + ": " + c.open_reason +
                                 "; its volume is not tracked");
  if (topo.closed_components.empty())
    summary.warnings.push_back("no closed component: volumes and drifts are left empty");
  if (topo.degenerate_triangles)
    summary.warnings.push_back(std::to_string(topo.degenerate_triangles) +
                               " degenerate triangles (a repeated vertex after welding) carry no volume");
  for (const std::string& w : ch.warnings) summary.warnings.push_back(w);

  if (!opt.output_dir.empty()) prepare_output_dir(opt.output_dir, opt.force);
  summary.report_path = opt.report_path.empty()
                            ? (std::filesystem::path(opt.output_dir) / "volume.csv").string()
                            : opt.report_path;

  const ObjWriter obj(ch);
  summary.rows.resize(times.size());
  unsigned threads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  threads = unsigned(std::min<size_t>(threads, times.size()));

  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mutex;
  auto work = [&] {
    try {
      FrameEvaluator eval(ch, topo, opt.oracle);
      std::string buffer;
      for (size_t k; !stop && (k = next.fetch_add(1)) < times.size();) {
        FrameRow& row = summary.rows[k];
        row.frame = k;
        eval.evaluate(clip, times[k], row);
        if (opt.format == OutputFormat::Obj) {
          std::string header = "# volskin frame " + std::to_string(k) + " time ";
          append_double(header, times[k]);
          header += '\n';
          obj.format(eval.positions().data(), eval.normals().data(), header, buffer);
          write_file_atomic((std::filesystem::path(opt.output_dir) / frame_name(k, "obj")).string(), buffer);
        }
        const size_t finished = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(mutex);
          progress(finished, times.size());
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < threads; ++i) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  for (const FrameRow& r : summary.rows) {
    if (!std::isnan(r.corrected_drift)) summary.max_abs_drift = std::max(summary.max_abs_drift, std::abs(r.corrected_drift));
    if (!std::isnan(r.exact_drift)) summary.max_abs_exact_drift = std::max(summary.max_abs_exact_drift, std::abs(r.exact_drift));
  }
  write_file_atomic(summary.report_path, format_report(summary.rows));
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace volskin
