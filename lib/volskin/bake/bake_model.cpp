#include "bake/bake_model.h"

#include "bake/bake_warnings.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

void count_parts(const Character& ch, const Topology& topo, BakeSummary& s) {
  s.parts = topo.components.size();
  s.closed_parts = topo.closed_components.size();
  size_t closed = 0;
  for (uint32_t v = 0; v < ch.vertex_count(); ++v) {
    const uint32_t c = topo.welded_component[topo.weld[v]];
    closed += c != UINT32_MAX && topo.components[c].closed;
  }
  s.closed_vertex_share = ch.vertex_count() ? double(closed) / ch.vertex_count() : 0;
}

}  // namespace

void check_cancel(const OutputOptions& opt) {
  if (opt.cancel && opt.cancel->load()) throw Interrupted("interrupted");
}

std::vector<double> BakeModel::first_frame_volumes(const Clip* clip, double t0) const {
  EvaluatorOptions probe_options;
  probe_options.oracle = false;
  probe_options.skinner = skinner.get();
  FrameEvaluator probe(ch, topo, nullptr, probe_options);
  FrameRow row;
  probe.evaluate(clip, t0, row);
  std::vector<double> volumes;
  for (const ComponentRow& r : probe.components()) volumes.push_back(r.skinned);
  return volumes;
}

BakeModel::BakeModel(const Character& character, const BakeOptions& opt)
    : ch(character), topo(build_topology(ch, {.close_holes = opt.close_holes})) {
  BakeSummary& summary = set_up;
  const bool correcting = opt.correction.method != CorrectionMethod::None;
  count_parts(ch, topo, summary);
  add_topology_warnings(ch, topo, {correcting, opt.strict, opt.close_holes}, summary.warnings);
  // Rigid parts keep their volume only where the target scales with the joint.
  const bool scaled = opt.reference == ReferenceVolume::Scaled || opt.reference == ReferenceVolume::Morphed;
  const std::vector<uint32_t> rigid = scaled ? rigid_parts(ch, topo) : std::vector<uint32_t>{};
  if (correcting) {
    corrector = std::make_unique<VolumeCorrector>(ch, topo, opt.correction);
    add_correction_warnings(topo, rigid, corrector->warnings(), summary.warnings);
  }
  summary.verdict = bake_verdict(topo, rigid.size(), correcting);
  eo = evaluator_options(opt);
  skinner = std::make_unique<Skinner>(ch, eo.skinning);
  eo.skinner = skinner.get();
}

}  // namespace volskin
