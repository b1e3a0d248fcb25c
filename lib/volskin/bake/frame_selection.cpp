#include "bake/frame_selection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "formats/registry.h"
#include "volskin/errors.h"

namespace volskin {

FrameRange select_frames(const BakeOptions& opt, const std::vector<double>& times) {
  const size_t K = times.size() - 1;
  auto grid = [&] {
    char buf[128];
    std::snprintf(buf, sizeof buf, "the clip has frames 0-%zu (%.6g s to %.6g s)", K, times.front(), times.back());
    return std::string(buf);
  };
  FrameRange r{opt.first_frame, std::min(opt.last_frame, K)};
  if (opt.first_frame > K) throw OptionError("frames", "starts at frame " + std::to_string(opt.first_frame) + ": " + grid());
  // By time: the grid frames with start_time <= t_k <= end_time.
  if (!std::isnan(opt.start_time))
    r.first = std::max(r.first, size_t(std::lower_bound(times.begin(), times.end(), opt.start_time) - times.begin()));
  if (!std::isnan(opt.end_time)) {
    const size_t past = size_t(std::upper_bound(times.begin(), times.end(), opt.end_time) - times.begin());
    if (past == 0) throw OptionError("frames", "ends before the first frame: " + grid());
    r.last = std::min(r.last, past - 1);
  }
  if (r.first > K || r.first > r.last) throw OptionError("frames", "selects no frame: " + grid());
  return r;
}

std::vector<size_t> frames_to_check(const std::vector<FrameRow>& rows) {
  std::vector<size_t> check;
  size_t worst = 0;
  for (size_t k = 0; k < rows.size(); ++k)
    if (std::abs(rows[k].exact_drift) > std::abs(rows[worst].exact_drift) || std::isnan(rows[worst].exact_drift))
      worst = k;
  for (size_t k : {size_t(0), rows.size() - 1, worst})
    if (std::isfinite(rows[k].exact_volume) && std::find(check.begin(), check.end(), k) == check.end())
      check.push_back(k);
  std::sort(check.begin(), check.end());
  return check;
}

std::vector<size_t> keep_whole_bake_checks(std::vector<FrameRow>& rows) {
  const std::vector<size_t> whole = frames_to_check(rows);
  std::vector<size_t> kept;
  for (size_t i = 0; i < rows.size(); ++i) {
    ExactMethod& m = rows[i].exact_method;
    if (m != ExactMethod::FastCgal) continue;
    if (std::binary_search(whole.begin(), whole.end(), i)) kept.push_back(i);
    else m = ExactMethod::Fast;
  }
  return kept;
}

void check_frames_in_grid(const Character& ch, const Clip* clip, const std::vector<size_t>& frames, size_t grid_size) {
  for (size_t k : frames)
    if (k >= grid_size)
      throw OptionError("frames", "frame " + std::to_string(k) + " is past the end of '" + (clip ? clip->name : "") +
                                      "' in " + ch.source + " (frames 0-" + std::to_string(grid_size - 1) + ")");
}

void check_frame_list(const BakeOptions& opt, bool range_selected) {
  if (range_selected) throw OptionError("frames", "give the frames as a list or as a range, not both");
  for (size_t i = 1; i < opt.frames.size(); ++i)
    if (opt.frames[i] <= opt.frames[i - 1]) throw OptionError("frames", "the frame list must be increasing");
  const FormatDescriptor& format = format_of(opt.format);
  if (format.frames == FrameRule::WholeClip) throw OptionError("frames", format.frames_refusal);
  if (opt.frames.back() - opt.frames.front() + 1 == opt.frames.size()) return;  // one run: a range
  if (format.frames == FrameRule::OneRange) throw OptionError("frames", format.frames_refusal);
  if (!opt.report_path.empty() || !opt.component_report_path.empty() || opt.output_dir.empty())
    throw OptionError("frames", "a list of frames writes its volume.csv into the output folder: give -o and no --report or --report-components");
}

}  // namespace volskin
