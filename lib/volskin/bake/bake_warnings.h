// What the bake tells the user besides the numbers: parts it cannot correct
// (open, inside out, capped), frames a component was left uncorrected in.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/topology.h"

namespace volskin {

/// Rest-mesh notes (capped holes, inside-out and open parts, no closed part,
/// degenerate triangles) and the loader's warnings, appended to `out`. Throws
/// InputError on an open part when `strict`.
void add_topology_warnings(const Character& ch, const Topology& topo, bool correcting, bool strict,
                           std::vector<std::string>& out);

/// One warning per closed component and reason for the frames it was left
/// uncorrected in; `skips[k * closed + i]`.
void add_skip_warnings(const Topology& topo, const std::vector<CorrectionSkip>& skips, size_t frames,
                       std::vector<std::string>& out);

/// The note about vertex-frames whose rig delta used a damped inverse.
std::string damped_warning(size_t vertex_frames);

}  // namespace volskin
