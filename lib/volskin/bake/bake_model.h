// The first phase of a bake: what it sets up from the character once, before
// any frame or sink -- the topology, the corrector, the base skinning and the
// evaluator's options -- with the summary's counts, verdict and rest-time
// warnings. Not copyable or movable: the corrector refers to the topology.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "rig/skinner.h"
#include "volskin/bake.h"
#include "volskin/correction.h"
#include "volskin/frame_evaluator.h"
#include "volskin/topology.h"

namespace volskin {

struct BakeModel {
  /// `t0`: the clip grid's first time (the first-frame reference is measured there).
  BakeModel(const Character& ch, const BakeOptions& opt, const Clip* clip, double t0, BakeSummary& summary);
  BakeModel(const BakeModel&) = delete;
  BakeModel& operator=(const BakeModel&) = delete;

  Topology topo;
  std::unique_ptr<VolumeCorrector> corrector;  // null without a correction
  std::unique_ptr<Skinner> skinner;
  EvaluatorOptions eo;                         // eo.skinner is skinner
};

}  // namespace volskin
