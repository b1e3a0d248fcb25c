// A frame list (BakeOptions::frames) baked on one Baker: its contiguous runs
// one after the other, each into a chunk folder, then merged into the output
// folder as one bake (farm.h, bake_frame_list).
#pragma once

#include "volskin/baker.h"

namespace volskin {

/// `options` holds the Baker's model options and a validated frame list.
/// Throws as bake(); after a failure the chunks are removed.
BakeSummary bake_frame_runs(const Baker& baker, const BakeOptions& options, const ProgressFn& progress);

}  // namespace volskin
