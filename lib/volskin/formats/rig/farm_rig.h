// Rig output on a farm (farm_rig.cpp): the tasks' per-frame deltas, and the
// rig assembled from them at the merge.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "volskin/bake.h"

namespace volskin {

/// The extension of a task's per-frame rig deltas (frame_NNNN.rigdelta).
constexpr const char* kRigDeltaExtension = "rigdelta";

/// The sink of a rig task (BakeOptions::make_sink): each frame's bind-space
/// deltas as frame_NNNN.rigdelta in the chunk, checked as the rig checks them.
std::unique_ptr<FrameSink> make_rig_delta_sink(const SinkSpec& spec);

/// True when `folder` holds rig deltas (merged, not yet assembled).
bool has_rig_deltas(const std::string& folder);

/// The rig of frames first..last of `o`'s clip of `ch` from the .rigdelta
/// files in `folder`, written as folder/<input stem>.glb (as a one-machine
/// bake of those frames writes it, with o.rig_storage and
/// o.rig_baked_clip_only); the .rigdelta files are removed. Returns its path.
/// Throws InputError for a missing or short delta file, OutputError.
std::string assemble_rig(const std::string& folder, const Character& ch, const BakeOptions& o, size_t first,
                         size_t last);

/// One clip of a rig of several (--animation all): its folder (below the
/// rig's), its options (animation set) and frames.
struct RigClipFolder {
  std::string folder;
  BakeOptions options;
  size_t first = 0, last = 0;
};

/// The rig of several clips of `ch` (ClipsRig's, byte for byte) from each
/// clip folder's .rigdelta files, written as <parent folder>/<input stem>.glb;
/// the .rigdelta files are removed. Returns its path.
std::string assemble_clips_rig(const std::vector<RigClipFolder>& clips, const Character& ch);

}  // namespace volskin
