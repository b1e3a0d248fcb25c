// Frame specs as farms write them, folder names, and a bake of a frame list
// as chunks merged into one folder.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "bake/frame_selection.h"
#include "bake/output_guard.h"
#include "bake/work_limits.h"
#include "farm/frame_list_bake.h"
#include "output/bake_folder.h"
#include "volskin/errors.h"
#include "volskin/farm.h"
#include "volskin/pose.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

size_t spec_number(std::string_view text, std::string_view item) {
  size_t k = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), k);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || k > 1000000000)
    throw OptionError("frames", "'" + std::string(item) +
                                    "' is not a frame K, a range A-B or a stepped range A-B:S (frame numbers up to 1e9)");
  return k;
}

// One item of a frame spec: K, A-B or A-B:S, appended to `out`.
void add_item(std::string_view item, std::vector<size_t>& out) {
  const size_t dash = item.find('-'), colon = item.find(':');
  if (dash == std::string_view::npos) {
    if (colon != std::string_view::npos) spec_number("", item);  // "5:2" is no item
    out.push_back(spec_number(item, item));
    return;
  }
  const size_t a = spec_number(item.substr(0, dash), item);
  const size_t end = colon == std::string_view::npos ? item.size() : colon;
  if (end < dash) spec_number("", item);
  const size_t b = spec_number(item.substr(dash + 1, end - dash - 1), item);
  const size_t step = colon == std::string_view::npos ? 1 : spec_number(item.substr(colon + 1), item);
  if (a > b) throw OptionError("frames", "'" + std::string(item) + "': the first frame is after the last");
  if (step == 0) throw OptionError("frames", "'" + std::string(item) + "': the step must be at least 1");
  if ((b - a) / step >= 1000000) throw OptionError("frames", "'" + std::string(item) + "' lists more than a million frames");
  for (size_t k = a; k <= b; k += step) out.push_back(k);
}

}  // namespace

std::vector<size_t> parse_frame_spec(const std::string& spec) {
  std::vector<size_t> frames;
  size_t from = 0;
  while (from <= spec.size()) {
    size_t to = spec.find(',', from);
    if (to == std::string::npos) to = spec.size();
    add_item(std::string_view(spec).substr(from, to - from), frames);
    from = to + 1;
  }
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

std::vector<FrameRun> frame_runs(const std::vector<size_t>& frames) {
  std::vector<FrameRun> runs;
  for (size_t k : frames) {
    if (!runs.empty() && runs.back().last + 1 == k) runs.back().last = k;
    else runs.push_back({k, k});
  }
  return runs;
}

std::string chunk_folder_name(const FrameRun& run) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04zu-%04zu", run.first, run.last);
  return buf;
}

std::string folder_name(const std::string& name, const std::string& fallback, std::set<std::string>& used) {
  std::string s;
  for (char c : name) s += std::isalnum((unsigned char)c) || c == '.' || c == '-' || c == '_' ? c : '_';
  if (s.empty() || s.find_first_not_of('.') == std::string::npos) s = fallback;
  std::string unique = s;
  for (int n = 2; used.count(unique); ++n) unique = s + "_" + std::to_string(n);
  used.insert(unique);
  return unique;
}

std::string clip_spec(const Character& ch, size_t i) {
  const std::string& name = ch.clips[i].name;
  if (!name.empty() && find_clip(ch, name) == &ch.clips[i]) return name;
  return std::to_string(i);
}

namespace {

// The summary of a frame list from its runs': counts and maxima added up, the
// warnings once each, the CGAL-checked frames those merge_chunks kept.
void add_run(BakeSummary& all, BakeSummary run) {
  if (all.frames == 0) all.early_warnings = run.early_warnings;
  all.clip_name = run.clip_name;
  all.frames += run.frames;
  all.measured_frames += run.measured_frames;
  all.max_abs_skinned_drift = std::max(all.max_abs_skinned_drift, run.max_abs_skinned_drift);
  all.max_abs_drift = std::max(all.max_abs_drift, run.max_abs_drift);
  all.max_abs_exact_drift = std::max(all.max_abs_exact_drift, run.max_abs_exact_drift);
  all.drift_defined |= run.drift_defined;
  if (!std::isnan(run.max_abs_lbs_drift))
    all.max_abs_lbs_drift = std::isnan(all.max_abs_lbs_drift) ? run.max_abs_lbs_drift
                                                              : std::max(all.max_abs_lbs_drift, run.max_abs_lbs_drift);
  all.estimate.bytes += run.estimate.bytes;
  all.estimate.seconds += run.estimate.seconds;
  all.estimate.frame_seconds = run.estimate.frame_seconds;
  all.estimate.sampled_frames += run.estimate.sampled_frames;
  all.parts = run.parts, all.closed_parts = run.closed_parts, all.closed_vertex_share = run.closed_vertex_share;
  all.exact_seconds += run.exact_seconds;
  all.cgal_check_seconds += run.cgal_check_seconds;
  for (const std::string& w : run.warnings)
    if (std::find(all.warnings.begin(), all.warnings.end(), w) == all.warnings.end()) all.warnings.push_back(w);
  if (all.verdict.empty()) all.verdict = run.verdict;
  all.rows.insert(all.rows.end(), run.rows.begin(), run.rows.end());
}

}  // namespace

BakeSummary bake_frame_list(const Character& ch, const BakeOptions& options, const ProgressFn& progress) {
  validate(options);
  const std::vector<FrameRun> runs = frame_runs(options.frames);
  if (runs.size() == 1) {
    BakeOptions o = options;
    o.frames.clear();
    o.first_frame = runs[0].first, o.last_frame = runs[0].last;
    return bake(ch, o, progress);
  }
  check_bake(ch, options);  // frames past the clip are refused before the set-up
  const Baker baker(ch, options);
  return bake_frame_runs(baker, options, progress);
}

BakeSummary bake_frame_runs(const Baker& baker, const BakeOptions& options, const ProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  const Character& ch = baker.character();
  BakeOptions o = options;
  o.frames.clear();
  const std::vector<FrameRun> runs = frame_runs(options.frames);
  auto run = [&](const FrameRun& r, const ProgressFn& p) {
    o.first_frame = r.first, o.last_frame = r.last;
    return baker.run(o, o, p);
  };
  if (runs.size() == 1) return run(runs[0], progress);
  const Clip* clip = find_clip(ch, options.animation);
  check_frames_in_grid(ch, clip, options.frames, sample_times(ch, clip, options).size());
  const std::vector<std::string> inputs = input_files(ch);
  check_outputs_not_inputs(ch, options, inputs);
  BakeSummary all;
  if (options.dry_run) {  // each run estimated, nothing written
    for (const FrameRun& r : runs) add_run(all, run(r, {}));
    all.first_frame = runs.front().first;
    return all;
  }
  const std::unique_ptr<OutputDirLock> lock = prepare_output_dir(options.output_dir, options.force, inputs);
  const fs::path chunks = fs::path(options.output_dir) / kChunksFolderName;
  size_t done = 0;
  try {
    fs::remove_all(chunks);
    o.force = false;
    for (const FrameRun& r : runs) {
      o.output_dir = (chunks / chunk_folder_name(r)).string();
      o.on_start = all.frames == 0 ? options.on_start : nullptr;  // the rest-time notes once
      const size_t before = done;
      add_run(all, run(r, [&](size_t d, size_t) {
                if (progress) progress(before + d, options.frames.size());
              }));
      done = all.frames;
    }
    merge_chunks(options.output_dir, options.frames);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(chunks, ec);
    throw;
  }
  all.first_frame = runs.front().first;
  all.output = options.output_dir;
  all.report_path = (fs::path(options.output_dir) / kReportFileName).string();
  if (options.exact_check == ExactCheck::Fast)
    for (size_t i : keep_whole_bake_checks(all.rows)) all.cgal_checked_frames.push_back(all.rows[i].frame);
  all.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return all;
}

}  // namespace volskin
