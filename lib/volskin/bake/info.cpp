#include "volskin/info.h"

#include <map>
#include <set>

#include "mesh/exact_volume.h"
#include "core/float_format.h"

namespace volskin {
namespace {

std::string num(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

std::string named(const std::string& kind, int i, const std::string& name) {
  return kind + " " + std::to_string(i) + (name.empty() ? "" : " '" + name + "'");
}

const char* path_name(ChannelPath p) {
  switch (p) {
    case ChannelPath::Translation: return "translation";
    case ChannelPath::Rotation: return "rotation";
    case ChannelPath::Scale: return "scale";
    default: return "weights";
  }
}

const char* interp_name(Interpolation i) {
  switch (i) {
    case Interpolation::Linear: return "LINEAR";
    case Interpolation::Step: return "STEP";
    default: return "CUBICSPLINE";
  }
}

}  // namespace

std::string describe(const Character& ch, const Topology& topo, bool exact) {
  std::string s;
  s += "file: " + ch.source + "\n";
  s += "skinned mesh nodes: " + std::to_string(ch.instances.size()) + "\n";
  for (const Instance& inst : ch.instances) {
    s += "  " + named("node", inst.node, ch.nodes[size_t(inst.node)].name) + ": " +
         named("mesh", inst.mesh, ch.mesh_names[size_t(inst.mesh)]) + ", skin " + std::to_string(inst.skin) +
         ", " + std::to_string(inst.vertex_count) + " vertices, " + std::to_string(inst.triangle_count) +
         " triangles" +
         (inst.morph_target_count ? ", " + std::to_string(inst.morph_target_count) + " morph targets" : "") + "\n";
    for (const PrimitiveRange& p : ch.primitives)
      if (ch.instances[size_t(p.instance)].node == inst.node)
        s += "    primitive " + std::to_string(p.primitive) + ": " + std::to_string(p.vertex_count) +
             " vertices, " + std::to_string(p.triangle_count) + " triangles" + (p.has_uv ? ", TEXCOORD_0" : "") + "\n";
  }
  s += "vertices: " + std::to_string(ch.vertex_count()) + " (" + std::to_string(topo.welded_count()) +
       " after welding coincident vertices)\n";
  s += "triangles: " + std::to_string(ch.triangle_count()) + "\n";
  s += "influences per vertex: up to " + std::to_string(ch.influences_per_vertex) + "\n";
  s += "skins: " + std::to_string(ch.skins.size()) + "\n";
  for (size_t i = 0; i < ch.skins.size(); ++i)
    s += "  " + named("skin", int(i), ch.skins[i].name) + ": " + std::to_string(ch.skins[i].joints.size()) + " joints\n";
  s += "animations: " + std::to_string(ch.clips.size()) + "\n";
  for (size_t i = 0; i < ch.clips.size(); ++i) {
    const Clip& c = ch.clips[i];
    std::map<std::string, int> paths;
    std::set<std::string> interps;
    for (const Channel& chn : c.channels) {
      ++paths[path_name(chn.path)];
      interps.insert(interp_name(chn.interpolation));
    }
    std::string ps, is;
    for (const auto& [k, v] : paths) ps += (ps.empty() ? "" : ", ") + std::to_string(v) + " " + k;
    for (const auto& k : interps) is += (is.empty() ? "" : ", ") + k;
    s += "  " + named("animation", int(i), c.name) + ": keys " + num(c.start) + " s to " + num(c.end) + " s, " +
         std::to_string(c.channels.size()) + " channels (" + ps + "), " + (is.empty() ? "no keys" : is) + "\n";
  }

  std::vector<double> exact_volumes(topo.closed_components.size(), 0.0);
  double exact_total = 0;
  if (exact && !topo.closed_components.empty()) {
    ExactVolume oracle(topo);
    exact_total = oracle.compute(topo.welded_rest.data(), exact_volumes.data());
  }
  s += "components: " + std::to_string(topo.components.size()) + " (" +
       std::to_string(topo.closed_components.size()) + " closed)\n";
  size_t closed_index = 0;
  for (const Component& c : topo.components) {
    s += "  " + c.label + ": " + std::to_string(c.vertex_count) + " vertices, " +
         std::to_string(c.triangle_count) + " triangles, ";
    if (c.closed) {
      const double v = exact ? exact_volumes[closed_index] : c.rest_volume;
      if (c.cap_triangles) s += "capped with " + std::to_string(c.cap_triangles) + " virtual triangles, ";
      s += "closed, rest volume " + num(v) + (exact ? " (exact)" : "") + (v < 0 ? " (negative: faces point inward)" : "") + "\n";
      ++closed_index;
    } else {
      s += "open: " + c.open_reason + "\n";
    }
  }
  if (!topo.closed_components.empty())
    s += "rest volume of closed components: " + num(exact ? exact_total : [&] {
           double t = 0;
           for (uint32_t ci : topo.closed_components) t += topo.components[ci].rest_volume;
           return t;
         }()) + (exact ? " (exact)" : "") + "\n";
  if (topo.degenerate_triangles)
    s += "degenerate triangles after welding: " + std::to_string(topo.degenerate_triangles) + "\n";
  s += "warnings: " + std::to_string(ch.warnings.size()) + "\n";
  for (const std::string& w : ch.warnings) s += "  " + w + "\n";
  return s;
}

}  // namespace volskin
