// What the bake tells the user besides the numbers, grouped so that each kind
// of note is one line with a count and the part that matters most ("161 open
// parts left uncorrected ... (largest: ...); try --close-holes"): parts it
// cannot correct (open, inside out, capped), parts with nothing to correct
// (rigidly bound to one joint), frames a part was left uncorrected in. A kind
// that concerns one part keeps the one-part wording.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/topology.h"

namespace volskin {

struct WarningContext {
  bool correcting = false;   // a correction method other than None
  bool strict = false;       // an open part is an error
  bool close_holes = false;  // holes were capped where possible
};

/// Rest-mesh notes (capped holes, inside-out and open parts, degenerate
/// triangles; no closed part is the verdict's, bake_verdict) and the loader's warnings (identical ones once, with
/// a count), appended to `out`. Throws InputError on an open part when strict.
void add_topology_warnings(const Character& ch, const Topology& topo, const WarningContext& ctx,
                           std::vector<std::string>& out);

/// Closed components (indices into topo.components) whose every vertex is
/// bound with weight 1 to one same joint, in instances without morph targets:
/// skinning moves them by one affine map, so their volume scales with the
/// joint exactly as the Scaled (and Morphed) target does.
std::vector<uint32_t> rigid_parts(const Character& ch, const Topology& topo);

/// One line for the `rigid` parts (nothing to correct), then the corrector's
/// notes ("component <label>: <note>", VolumeCorrector::warnings) grouped by
/// note, those of the rigid parts left out.
void add_correction_warnings(const Topology& topo, const std::vector<uint32_t>& rigid,
                             const std::vector<std::string>& corrector_notes, std::vector<std::string>& out);

/// Non-empty when the bake has nothing to correct: no closed part, or (when
/// correcting) every closed part among the `rigid` ones.
std::string bake_verdict(const Topology& topo, size_t rigid, bool correcting);

/// One line per reason for the frames parts were left uncorrected in
/// (`skips[k * closed + i]` for the k-th frame baked, grid index first_frame + k).
void add_skip_warnings(const Topology& topo, const std::vector<CorrectionSkip>& skips, size_t frames, size_t first_frame,
                       std::vector<std::string>& out);

/// The note about vertex-frames whose rig delta used a damped inverse.
std::string damped_warning(size_t vertex_frames);

}  // namespace volskin
