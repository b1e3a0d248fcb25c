#include "bake/bake_warnings.h"

#include <map>

#include "volskin/errors.h"

namespace volskin {
namespace {

const char* skip_reason(CorrectionSkip s) {
  switch (s) {
    case CorrectionSkip::TooLarge: return "need a volume change beyond --max-change; left uncorrected";
    case CorrectionSkip::SignFlip: return "are turned inside out by the skinning (volume changes sign); left uncorrected";
    case CorrectionSkip::NoFreedom: return "have no vertex free to move (zero volume gradient); left uncorrected";
    case CorrectionSkip::Widened:
      return "would have folded at the joint: corrected over the whole part with uniform weighting instead";
    default: return nullptr;
  }
}

}  // namespace

void add_topology_warnings(const Character& ch, const Topology& topo, bool correcting, bool strict,
                           std::vector<std::string>& out) {
  for (const Component& c : topo.components) {
    if (c.cap_triangles)
      out.push_back("component " + c.label + ": holes capped with " + std::to_string(c.cap_triangles) +
                    " virtual triangles for its volume (--close-holes; not written out)");
    if (c.closed) {
      if (c.rest_volume < 0)
        out.push_back("component " + c.label + " is inside out (negative volume " + std::to_string(c.rest_volume) +
                      "); its signed volume is kept");
      continue;
    }
    if (strict)
      throw InputError(ch.source, "meshes", "open component " + c.label + ": " + c.open_reason +
                                                " (strict mode, --strict in the CLI: every component must be closed)");
    out.push_back("open component " + c.label + ": " + c.open_reason +
                  (correcting ? "; left uncorrected and not in the volumes" : "; not in the volumes"));
  }
  if (topo.closed_components.empty()) out.push_back("no closed component: volumes and drifts are left empty");
  if (topo.degenerate_triangles)
    out.push_back(std::to_string(topo.degenerate_triangles) +
                  " degenerate triangles (a repeated vertex after welding) carry no volume");
  for (const std::string& w : ch.warnings) out.push_back(w);
}

void add_skip_warnings(const Topology& topo, const std::vector<CorrectionSkip>& skips, size_t frames,
                       std::vector<std::string>& out) {
  const size_t nc = topo.closed_components.size();
  for (size_t i = 0; i < nc; ++i) {
    std::map<CorrectionSkip, std::vector<size_t>> by_reason;
    for (size_t k = 0; k < frames; ++k)
      if (skip_reason(skips[k * nc + i])) by_reason[skips[k * nc + i]].push_back(k);
    for (const auto& [reason, list] : by_reason) {
      std::string text;
      for (size_t j = 0; j < list.size() && j < 10; ++j) text += (j ? ", " : "") + std::to_string(list[j]);
      if (list.size() > 10) text += ", ...";
      out.push_back("component " + topo.components[topo.closed_components[i]].label + ": " +
                    std::to_string(list.size()) + " frames (" + text + ") " + skip_reason(reason));
    }
  }
}

std::string damped_warning(size_t n) {
  return std::to_string(n) +
         " vertex-frames have a near-singular blended skinning matrix (a joint scaled to nearly 0): "
         "their morph deltas use a damped least-squares inverse and may not replay exactly";
}

}  // namespace volskin
