// The first phase of a bake (what a Baker builds once): from the character and
// the model options, the topology, the corrector, the base skinning and the
// evaluator's options, with the summary's counts, verdict and rest-time
// warnings; and the second phase, bake_range, which bakes one range of frames
// with it. Not copyable or movable: the corrector refers to the topology.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "bake/frame_selection.h"
#include "rig/skinner.h"
#include "volskin/bake.h"
#include "volskin/correction.h"
#include "volskin/frame_evaluator.h"
#include "volskin/topology.h"

namespace volskin {

struct BakeModel {
  /// Uses the model options of `opt` (and its threads); checks nothing.
  BakeModel(const Character& ch, const BakeOptions& opt);
  BakeModel(const BakeModel&) = delete;
  BakeModel& operator=(const BakeModel&) = delete;

  /// Each closed part's skinned volume at `t0` (the clip grid's first time),
  /// for ReferenceVolume::FirstFrame: measured there whatever the frames
  /// selected, so that chunks of a bake agree.
  std::vector<double> first_frame_volumes(const Clip* clip, double t0) const;

  const Character& ch;
  Topology topo;
  std::unique_ptr<VolumeCorrector> corrector;  // null without a correction
  std::unique_ptr<Skinner> skinner;
  EvaluatorOptions eo;  // eo.skinner is skinner; no first-frame volumes
  BakeSummary set_up;   // parts, closed parts and their share, warnings, verdict
  double seconds = 0;   // the set-up's wall-clock time (set by whoever builds it)
};

/// The frames `opt` selects (no frame list), checked before any set-up:
/// the input document where the format needs it, cancellation, the clip, its
/// grid, the range and the work limits. Throws as bake().
struct RunFrames {
  const Clip* clip = nullptr;
  std::vector<double> grid;
  FrameRange range;
};
RunFrames prepare_run(const Character& ch, const BakeOptions& opt);

/// Throws Interrupted once opt.cancel is set.
void check_cancel(const OutputOptions& opt);

/// Bakes the range of frames `opt` selects (no frame list) with `model`, whose
/// model options must be `opt`'s: the summary starts from model.set_up.
/// `opt` is validated (validate_run); throws as bake().
BakeSummary bake_range(const BakeModel& model, const BakeOptions& opt, const ProgressFn& progress);

}  // namespace volskin
