#include "bake/frame_selection.h"

#include <algorithm>
#include <cmath>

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

}  // namespace volskin
