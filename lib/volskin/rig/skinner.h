// The base skinnings' implementation (the Skinner and the one-off calls are
// declared in the public volskin/skinning.h): the Skinner's constructor and
// per-joint decomposition (skinner.cpp), the per-vertex DQS and CoR blend
// (blended_skinning.cpp), CoR's centres (cor_centers.cpp) and the 3x3
// rotation arithmetic (polar_decomposition.cpp).
#pragma once

#include <cstdint>

#include "rig/polar_decomposition.h"
#include "volskin/skinning.h"

namespace volskin {

// Flags in Skinner::main_ beside the main influence slot.
constexpr uint32_t kSingleInfluence = 0x80000000u;  // one joint, weight 1: M_j p
constexpr uint32_t kNoInfluence = 0x40000000u;      // no weight (with kSingleInfluence): the zero matrix, as LBS

}  // namespace volskin
