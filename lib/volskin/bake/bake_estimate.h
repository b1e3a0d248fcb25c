// What a bake will cost, known before it writes anything: the bytes its
// format's sink estimates and the time from a short measured sample.
#pragma once

#include <vector>

#include "volskin/bake.h"
#include "volskin/frame_evaluator.h"

namespace volskin {

/// What the estimate needs of the bake's set-up.
struct EstimateInputs {
  const Character& ch;
  const Topology& topo;
  const VolumeCorrector* corrector;  // null: no correction
  const EvaluatorOptions& eo;        // as the frames are evaluated
  const Clip* clip;
  const std::vector<double>& times;  // of the frames baked
  const FrameSink& sink;
  const BakeOptions& opt;
  double setup_seconds;              // already spent (load excluded)
};

/// Bytes from the sink (FrameSink::estimated_bytes: one function per format);
/// seconds from a few frames evaluated here on one thread (up to
/// kEstimateSamples, spread over the frames, within about 0.3 s), scaled by
/// the frames and threads, plus a model of the writing (bytes per second) and
/// of CGAL's check (a multiple of the sampled fast exact volume's time).
BakeEstimate estimate_bake_cost(const EstimateInputs& in);

constexpr size_t kEstimateSamples = 3;

}  // namespace volskin
