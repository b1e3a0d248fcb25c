#include "bake/bake_warnings.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/frame_list.h"
#include "volskin/errors.h"

namespace volskin {
namespace {

const char* skip_reason(CorrectionSkip s) {
  switch (s) {
    case CorrectionSkip::TooLarge: return "need a volume change beyond --max-change; left uncorrected";
    case CorrectionSkip::SignFlip: return "are turned inside out by the skinning (volume changes sign); left uncorrected";
    case CorrectionSkip::NoFreedom: return "have no vertex free to move (zero volume gradient); left uncorrected";
    case CorrectionSkip::Widened:
      return "would have folded at the joint: the joint kept what it could take, the whole part (uniform weighting) the rest";
    default: return nullptr;
  }
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// The part that matters most in a group: the largest (by |volume| when
// closed, by triangles and then area when open).
const Component* largest(const std::vector<const Component*>& parts) {
  return *std::max_element(parts.begin(), parts.end(), [](const Component* a, const Component* b) {
    if (a->closed) return std::abs(a->rest_volume) < std::abs(b->rest_volume);
    return a->triangle_count != b->triangle_count ? a->triangle_count < b->triangle_count : a->rest_area < b->rest_area;
  });
}

// The advice to cap holes only where capping closes parts (never a flat
// sheet), with the count it closes.
void open_warning(const std::vector<const Component*>& open, bool correcting, size_t closable,
                  std::vector<std::string>& out) {
  if (open.empty()) return;
  const char* fate = correcting ? "left uncorrected and not in the volumes" : "not in the volumes";
  const std::string hint = !closable              ? ""
                           : open.size() == 1     ? "; --close-holes (the default) closes it"
                           : closable == open.size() ? "; --close-holes (the default) closes them all"
                                                     : "; --close-holes (the default) closes " + std::to_string(closable) +
                                                           " of them";
  if (open.size() == 1) {
    out.push_back("open component " + open[0]->label + ": " + open[0]->open_reason + "; " + fate + hint);
    return;
  }
  const Component* big = largest(open);
  out.push_back(std::to_string(open.size()) + " open parts " + fate + " (largest: " + big->label + ", " +
                std::to_string(big->triangle_count) + " triangles, " + big->open_reason + ")" + hint);
}

// Identical lines once, with a count.
void add_counted(const std::vector<std::string>& lines, std::vector<std::string>& out) {
  std::vector<std::pair<std::string, size_t>> counted;
  for (const std::string& l : lines) {
    auto it = std::find_if(counted.begin(), counted.end(), [&](const auto& c) { return c.first == l; });
    if (it == counted.end()) counted.push_back({l, 1});
    else ++it->second;
  }
  for (const auto& [l, n] : counted) out.push_back(n == 1 ? l : l + " (" + std::to_string(n) + " times)");
}

}  // namespace

void add_topology_warnings(const Character& ch, const Topology& topo, const WarningContext& ctx,
                           std::vector<std::string>& out) {
  std::vector<const Component*> capped, inside_out, open;
  size_t caps = 0;
  for (const Component& c : topo.components) {
    if (c.cap_triangles) capped.push_back(&c), caps += c.cap_triangles;
    if (c.closed) {
      if (c.rest_volume < 0) inside_out.push_back(&c);
      continue;
    }
    if (ctx.strict)
      throw InputError(ch.source, "meshes", "open component " + c.label + ": " + c.open_reason +
                                                " (strict mode, --strict in the CLI: every component must be closed)");
    open.push_back(&c);
  }
  if (capped.size() == 1)
    out.push_back("component " + capped[0]->label + ": holes capped with " + std::to_string(caps) +
                  " virtual triangles for its volume (--close-holes; not written out)");
  else if (!capped.empty())
    out.push_back(std::to_string(capped.size()) + " parts: holes capped with " + std::to_string(caps) +
                  " virtual triangles in all for their volumes (--close-holes; not written out; largest: " +
                  largest(capped)->label + ")");
  if (inside_out.size() == 1)
    out.push_back("component " + inside_out[0]->label + " is inside out (negative volume " +
                  num(inside_out[0]->rest_volume) + "); its signed volume is kept");
  else if (!inside_out.empty())
    out.push_back(std::to_string(inside_out.size()) + " closed parts are inside out (negative volume; largest: " +
                  largest(inside_out)->label + "); their signed volumes are kept");
  open_warning(open, ctx.correcting, ctx.close_holes ? 0 : closable_parts(topo), out);
  if (topo.degenerate_triangles)
    out.push_back(std::to_string(topo.degenerate_triangles) +
                  " degenerate triangles (a repeated vertex after welding) carry no volume");
  add_counted(ch.warnings, out);
}

std::vector<uint32_t> rigid_parts(const Character& ch, const Topology& topo) {
  const size_t width = size_t(ch.influences_per_vertex);
  std::vector<uint32_t> parts;
  for (uint32_t ci : topo.closed_components) {
    const Component& c = topo.components[ci];
    if (c.instance < 0 || ch.instances[size_t(c.instance)].morph_target_count) continue;
    int64_t joint = -1;
    bool rigid = c.vertex_count > 0;
    for (uint32_t k = 0; k < c.vertex_count && rigid; ++k) {
      const uint32_t v = topo.representative[topo.component_vertices[c.first_vertex + k]];
      int64_t sole = -1;
      for (size_t i = 0; i < width; ++i)
        if (ch.influence_weights[v * width + i] == 1.0) sole = ch.influence_joints[v * width + i];
      rigid = sole >= 0 && (joint < 0 || sole == joint);
      joint = sole;
    }
    if (rigid) parts.push_back(ci);
  }
  return parts;
}

void add_correction_warnings(const Topology& topo, const std::vector<uint32_t>& rigid,
                             const std::vector<std::string>& corrector_notes, std::vector<std::string>& out) {
  std::vector<const Component*> rigid_list;
  for (uint32_t ci : rigid) rigid_list.push_back(&topo.components[ci]);
  // The corrector's notes name one part each ("component <label>: <note>"):
  // grouped by note, and left out for the rigid parts named above.
  std::vector<std::pair<std::string, std::vector<const Component*>>> notes;
  std::vector<std::string> other;
  for (const std::string& n : corrector_notes) {
    const Component* part = nullptr;
    for (const Component& c : topo.components)
      if (n.rfind("component " + c.label + ": ", 0) == 0 && (!part || c.label.size() > part->label.size())) part = &c;
    if (!part) {
      other.push_back(n);
      continue;
    }
    if (std::find(rigid_list.begin(), rigid_list.end(), part) != rigid_list.end()) continue;
    const std::string note = n.substr(part->label.size() + 12);
    auto it = std::find_if(notes.begin(), notes.end(), [&](const auto& g) { return g.first == note; });
    if (it == notes.end()) notes.push_back({note, {part}});
    else it->second.push_back(part);
  }
  if (rigid_list.size() == 1)
    out.push_back("component " + rigid_list[0]->label +
                  " is rigidly bound to one joint: plain skinning keeps its volume, nothing to correct");
  else if (!rigid_list.empty())
    out.push_back(std::to_string(rigid_list.size()) +
                  " parts rigidly bound to one joint: plain skinning keeps their volume, nothing to correct (largest: " +
                  largest(rigid_list)->label + ")");
  for (const auto& [note, parts] : notes)
    out.push_back(parts.size() == 1 ? "component " + parts[0]->label + ": " + note
                                    : std::to_string(parts.size()) + " parts: " + note + " (largest: " +
                                          largest(parts)->label + ")");
  add_counted(other, out);
}

std::string bake_verdict(const Topology& topo, size_t rigid, bool correcting) {
  if (topo.closed_components.empty())
    return "no closed part: there is no volume to keep, so nothing to correct; volumes and drifts are left empty";
  if (correcting && rigid == topo.closed_components.size())
    return "every closed part is rigidly bound to one joint: plain skinning keeps their volume, nothing to correct";
  return "";
}

void add_skip_warnings(const Topology& topo, const std::vector<CorrectionSkip>& skips, size_t frames, size_t first_frame,
                       std::vector<std::string>& out) {
  const size_t nc = topo.closed_components.size();
  // Per reason: the parts and their frames (grid indices).
  std::map<CorrectionSkip, std::vector<std::pair<const Component*, std::vector<size_t>>>> by_reason;
  for (size_t i = 0; i < nc; ++i) {
    std::map<CorrectionSkip, std::vector<size_t>> mine;
    for (size_t k = 0; k < frames; ++k)
      if (skip_reason(skips[k * nc + i])) mine[skips[k * nc + i]].push_back(first_frame + k);
    for (auto& [reason, list] : mine)
      by_reason[reason].push_back({&topo.components[topo.closed_components[i]], std::move(list)});
  }
  for (const auto& [reason, parts] : by_reason) {
    if (parts.size() == 1) {
      out.push_back("component " + parts[0].first->label + ", " + frame_list(parts[0].second) + ": " +
                    skip_reason(reason));
      continue;
    }
    size_t total = 0, most = 0;
    for (size_t j = 0; j < parts.size(); ++j) {
      total += parts[j].second.size();
      if (parts[j].second.size() > parts[most].second.size()) most = j;
    }
    out.push_back(std::to_string(parts.size()) + " parts in " + std::to_string(total) + " part-frames " +
                  skip_reason(reason) + " (most: " + parts[most].first->label + ", " +
                  frame_list(parts[most].second) + ")");
  }
}

std::string damped_warning(size_t n) {
  return std::to_string(n) +
         " vertex-frames have a near-singular blended skinning matrix (a joint scaled to nearly 0): "
         "their morph deltas use a damped least-squares inverse and may not replay exactly";
}

}  // namespace volskin
