// The work limits of a bake (BakeOptions::max_*): checked from counts and
// estimates before anything is allocated or the output folder is touched, so
// that a small file cannot ask for hours, gigabytes or terabytes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "volskin/bake.h"
#include "volskin/character.h"
#include "volskin/frame_sink.h"

namespace volskin {

/// The clip's frame grid at opt.fps (the rest pose alone without a clip),
/// refused before it is allocated when it holds more than opt.max_frames
/// frames (a clip may span 1e30 s). Throws LimitError.
std::vector<double> sample_times(const Character& ch, const Clip* clip, const BakeOptions& opt);

/// Vertex-frames and instancing against their limits. Throws LimitError.
void check_work_limits(const Character& ch, const BakeOptions& opt, size_t frames);

/// The sink's size estimate against opt.max_output_bytes (LimitError) and
/// against the free space of the output's filesystem (OutputError).
void check_output_limit(const Character& ch, const FrameSink& sink, const BakeOptions& opt, size_t frames);

}  // namespace volskin
