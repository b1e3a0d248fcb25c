// The rig's morph targets: which frames need one, per skinned node. A frame
// whose deltas on a node are all zero in float32 needs none (its weight would
// multiply nothing), and frames with the same float32 deltas on a node share
// one target (the weights channel then sums their hat functions), so a rig
// with nothing to correct gets no targets at all and a clip that repeats a
// pose, or several clips that start at the same pose, store it once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "volskin/character.h"

namespace volskin {

/// One frame's bind-space deltas, float32, the non-zero ones only.
struct RigFrameDeltas {
  std::vector<uint32_t> vertex;  // Character vertex, increasing
  std::vector<float> delta;      // 3 per entry of `vertex` (no -0: stored as +0)
};

/// Per Character instance: its targets and which frame each one stores.
struct InstanceTargets {
  std::vector<size_t> frame;      // per target: a frame whose deltas it holds
  std::vector<int> of_frame;      // per frame: its target, -1 for none
  size_t count() const { return frame.size(); }
};

/// The targets of every instance of `ch` for `frames` (all frames of all
/// clips, back to back), in order of first use.
std::vector<InstanceTargets> distinct_targets(const Character& ch, const std::vector<RigFrameDeltas>& frames);

/// The entries of `f` in [first, first + count): [lo, hi) indices into f.vertex.
void vertex_span(const RigFrameDeltas& f, uint32_t first, uint32_t count, size_t& lo, size_t& hi);

}  // namespace volskin
