// Which frames of the clip's grid a bake writes (BakeOptions::first_frame,
// last_frame, start_time, end_time).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "volskin/bake.h"

namespace volskin {

struct FrameRange {
  size_t first = 0, last = 0;  // grid indices, inclusive
};

/// The frames of `times` (the whole grid, t_0..t_K) that `options` selects.
/// Throws OptionError ("frames") when the selection holds no frame of the grid
/// or starts past its end, naming the grid's frames and times.
FrameRange select_frames(const BakeOptions& options, const std::vector<double>& times);

}  // namespace volskin
