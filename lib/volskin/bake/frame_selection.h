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

/// The frames CGAL re-checks after an ExactCheck::Fast bake of `rows`: the
/// first, the last and the worst (largest |exact_drift|), those with a finite
/// exact volume (CGAL takes no infinities); indices into `rows`, increasing.
/// The worst of a chunk holding the worst of the whole is that frame, so the
/// frames a one-machine bake checks are among those its chunks checked.
std::vector<size_t> frames_to_check(const std::vector<FrameRow>& rows);

/// The rows of chunks joined in frame order, marked as a one-machine bake of
/// them marks its own: fast+cgal only on the frames frames_to_check(rows)
/// picks (and there only where the chunk's check ran), fast elsewhere. Returns
/// the indices of the rows left fast+cgal.
std::vector<size_t> keep_whole_bake_checks(std::vector<FrameRow>& rows);

/// Throws OptionError("frames") naming the first of `frames` past the end of
/// the clip's grid of `grid_size` frames, the clip and the file.
void check_frames_in_grid(const Character& ch, const Clip* clip, const std::vector<size_t>& frames, size_t grid_size);

/// BakeOptions::frames checked (validate()): increasing, not with a range
/// (`range_selected`) or vat output; beyond one run, not with rig output, a
/// report path or without an output folder. Throws OptionError("frames").
void check_frame_list(const BakeOptions& options, bool range_selected);

}  // namespace volskin
