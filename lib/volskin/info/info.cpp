#include "volskin/info.h"

#include <nlohmann/json.hpp>

#include <map>
#include <set>

#include "core/float_format.h"
#include "mesh/exact_volume.h"
#include "rig/skinning.h"
#include "volskin/pose.h"

namespace volskin {
namespace {

using json = nlohmann::ordered_json;

std::string num(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

std::string named(const std::string& kind, int i, const std::string& name) {
  return kind + " " + std::to_string(i) + (name.empty() ? "" : " '" + name + "'");
}

// "animation 0 'Walk'", or for an unnamed clip "animation 0 animation_0
// (unnamed)": as bake names its folder and accepts it for --animation.
std::string clip_text(const std::string& kind, const json& a) {
  const std::string name = a["name"];
  if (!name.empty()) return named(kind, a["index"], name);
  return kind + " " + std::to_string(int(a["index"])) + " " + std::string(a["label"]) + " (unnamed)";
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

// Everything describe() prints, gathered once; the three formats render it.
json nodes_info(const Character& ch) {
  json nodes = json::array();
  for (size_t i = 0; i < ch.instances.size(); ++i) {
    const Instance& inst = ch.instances[i];
    json prims = json::array();
    for (const PrimitiveRange& p : ch.primitives)
      if (p.instance == int(i))
        prims.push_back({{"primitive", p.primitive}, {"vertices", p.vertex_count}, {"triangles", p.triangle_count},
                         {"texcoord0", p.has_uv}});
    nodes.push_back({{"node", inst.node}, {"name", ch.nodes[size_t(inst.node)].name}, {"mesh", inst.mesh},
                     {"mesh_name", ch.mesh_names[size_t(inst.mesh)]}, {"skin", inst.skin},
                     {"vertices", inst.vertex_count}, {"triangles", inst.triangle_count},
                     {"morph_targets", inst.morph_target_count}, {"primitives", prims}});
  }
  return nodes;
}

json animations_info(const Character& ch) {
  json anims = json::array();
  for (size_t i = 0; i < ch.clips.size(); ++i) {
    const Clip& c = ch.clips[i];
    std::map<std::string, int> paths;
    std::set<std::string> interps;
    for (const Channel& chn : c.channels) {
      ++paths[path_name(chn.path)];
      interps.insert(interp_name(chn.interpolation));
    }
    anims.push_back({{"index", i}, {"name", c.name}, {"label", clip_label(ch, i)}, {"start", c.start}, {"end", c.end},
                     {"channels", c.channels.size()}, {"paths", paths}, {"interpolations", interps}});
  }
  return anims;
}

json components_info(const Topology& topo, bool exact, double& total) {
  std::vector<double> exact_volumes(topo.closed_components.size(), 0.0);
  total = 0;
  if (exact && !topo.closed_components.empty()) total = ExactVolume(topo).compute(topo.welded_rest.data(), exact_volumes.data());
  json parts = json::array();
  size_t closed_index = 0;
  for (const Component& c : topo.components) {
    json p = {{"label", c.label}, {"vertices", c.vertex_count}, {"triangles", c.triangle_count}, {"closed", c.closed}};
    if (c.closed) {
      const double v = exact ? exact_volumes[closed_index++] : c.rest_volume;
      if (!exact) total += v;
      p["rest_volume"] = v;
      p["cap_triangles"] = c.cap_triangles;
    } else {
      p["open_reason"] = c.open_reason;
    }
    parts.push_back(p);
  }
  return parts;
}

// The bounding box of the rest pose as the frames show it: skinned, world space.
json extent_info(const Character& ch) {
  Pose pose = make_pose(ch);
  evaluate_skeleton(ch, pose);
  std::vector<double> p(size_t(ch.vertex_count()) * 3);
  skin_positions(ch, pose, p.data());
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t i = 0; i < p.size(); ++i) {
    const size_t c = i % 3;
    lo[c] = i < 3 ? p[i] : std::min(lo[c], p[i]);
    hi[c] = i < 3 ? p[i] : std::max(hi[c], p[i]);
  }
  const double d[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
  return {{"min", {lo[0], lo[1], lo[2]}},
          {"max", {hi[0], hi[1], hi[2]}},
          {"size", {d[0], d[1], d[2]}},
          {"diagonal", std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])}};
}

json gather(const Character& ch, const Topology& topo, bool exact) {
  json skins = json::array();
  for (size_t i = 0; i < ch.skins.size(); ++i)
    skins.push_back({{"index", i}, {"name", ch.skins[i].name}, {"joints", ch.skins[i].joints.size()}});
  double total = 0;
  json parts = components_info(topo, exact, total);
  json j = {{"file", ch.source},
            {"skinned_nodes", nodes_info(ch)},
            {"vertices", ch.vertex_count()},
            {"welded_vertices", topo.welded_count()},
            {"triangles", ch.triangle_count()},
            {"influences_per_vertex", ch.influences_per_vertex},
            {"skins", skins},
            {"animations", animations_info(ch)},
            {"components", parts},
            {"closed_components", topo.closed_components.size()},
            {"rest_volume", topo.closed_components.empty() ? json(nullptr) : json(total)},
            {"exact", exact},
            {"degenerate_triangles", topo.degenerate_triangles},
            {"extent", extent_info(ch)},
            {"closable_parts", closable_parts(topo)},
            {"warnings", ch.warnings}};
  return j;
}

std::string node_text(const json& n) {
  std::string s = "  " + named("node", n["node"], n["name"]) + ": " + named("mesh", n["mesh"], n["mesh_name"]) +
                  ", skin " + std::to_string(int(n["skin"])) + ", " + std::to_string(int(n["vertices"])) +
                  " vertices, " + std::to_string(int(n["triangles"])) + " triangles" +
                  (int(n["morph_targets"]) ? ", " + std::to_string(int(n["morph_targets"])) + " morph targets" : "") + "\n";
  for (const json& p : n["primitives"])
    s += "    primitive " + std::to_string(int(p["primitive"])) + ": " + std::to_string(int(p["vertices"])) +
         " vertices, " + std::to_string(int(p["triangles"])) + " triangles" + (p["texcoord0"] ? ", TEXCOORD_0" : "") + "\n";
  return s;
}

std::string animation_text(const json& a) {
  std::string ps, is;
  for (const auto& [k, v] : a["paths"].items()) ps += (ps.empty() ? "" : ", ") + std::to_string(int(v)) + " " + k;
  for (const json& k : a["interpolations"]) is += (is.empty() ? "" : ", ") + std::string(k);
  return "  " + clip_text("animation", a) + ": keys " + num(a["start"]) + " s to " + num(a["end"]) +
         " s, " + std::to_string(int(a["channels"])) + " channels (" + ps + "), " + (is.empty() ? "no keys" : is) + "\n";
}

std::string extent_text(const json& e) {
  const json& d = e["size"];
  char buf[160];
  std::snprintf(buf, sizeof buf, "extent (rest pose, world space): %.6g x %.6g x %.6g, diagonal %.6g\n", double(d[0]),
                double(d[1]), double(d[2]), double(e["diagonal"]));
  return buf;
}

std::string text(const json& j) {
  const bool exact = j["exact"];
  std::string s = "file: " + std::string(j["file"]) + "\n";
  s += "skinned mesh nodes: " + std::to_string(j["skinned_nodes"].size()) + "\n";
  for (const json& n : j["skinned_nodes"]) s += node_text(n);
  s += "vertices: " + std::to_string(int(j["vertices"])) + " (" + std::to_string(int(j["welded_vertices"])) +
       " after welding coincident vertices)\n";
  s += "triangles: " + std::to_string(int(j["triangles"])) + "\n";
  s += "influences per vertex: up to " + std::to_string(int(j["influences_per_vertex"])) + "\n";
  s += "skins: " + std::to_string(j["skins"].size()) + "\n";
  for (const json& k : j["skins"]) s += "  " + named("skin", k["index"], k["name"]) + ": " + std::to_string(int(k["joints"])) + " joints\n";
  s += "animations: " + std::to_string(j["animations"].size()) + "\n";
  for (const json& a : j["animations"]) s += animation_text(a);
  s += "components: " + std::to_string(j["components"].size()) + " (" + std::to_string(int(j["closed_components"])) + " closed)\n";
  for (const json& c : j["components"]) {
    s += "  " + std::string(c["label"]) + ": " + std::to_string(int(c["vertices"])) + " vertices, " +
         std::to_string(int(c["triangles"])) + " triangles, ";
    if (!c["closed"]) {
      s += "open: " + std::string(c["open_reason"]) + "\n";
      continue;
    }
    const double v = c["rest_volume"];
    if (int(c["cap_triangles"])) s += "capped with " + std::to_string(int(c["cap_triangles"])) + " virtual triangles, ";
    s += "closed, rest volume " + num(v) + (exact ? " (exact)" : "") + (v < 0 ? " (negative: faces point inward)" : "") + "\n";
  }
  if (const size_t n = j["closable_parts"]; n)
    s += std::to_string(n) + " open part" + (n == 1 ? "" : "s") + " close" + (n == 1 ? "s" : "") +
         " with --close-holes (the default of info and bake)\n";
  if (!j["rest_volume"].is_null())
    s += "rest volume of closed components: " + num(j["rest_volume"]) + (exact ? " (exact)" : "") + "\n";
  if (int(j["degenerate_triangles"])) s += "degenerate triangles after welding: " + std::to_string(int(j["degenerate_triangles"])) + "\n";
  s += extent_text(j["extent"]);
  s += "warnings: " + std::to_string(j["warnings"].size()) + "\n";
  for (const json& w : j["warnings"]) s += "  " + std::string(w) + "\n";
  return s;
}

// A few lines: the counts, the clips, the parts and the extent.
std::string summary(const json& j) {
  size_t joints = 0;
  for (const json& k : j["skins"]) joints += size_t(k["joints"]);
  std::string s = std::string(j["file"]) + ": " + std::to_string(int(j["vertices"])) + " vertices, " +
                  std::to_string(int(j["triangles"])) + " triangles, " + std::to_string(j["skinned_nodes"].size()) +
                  " skinned mesh nodes, " + std::to_string(j["skins"].size()) + " skins (" + std::to_string(joints) +
                  " joints)\n";
  s += "animations: " + std::to_string(j["animations"].size());
  size_t shown = 0;
  for (const json& a : j["animations"]) {
    if (shown++ == 6) {
      s += ", ...";
      break;
    }
    char range[64];
    std::snprintf(range, sizeof range, " %.4g-%.4g s", double(a["start"]), double(a["end"]));
    s += (shown == 1 ? ": " : ", ") + clip_text("", a).substr(1) + range;
  }
  const size_t parts = j["components"].size(), closed = j["closed_components"];
  s += "\ncomponents: " + std::to_string(parts) + " (" + std::to_string(closed) + " closed, " +
       std::to_string(parts - closed) + " open)";
  if (!j["rest_volume"].is_null()) s += ", rest volume " + num(j["rest_volume"]) + (j["exact"] ? " (exact)" : "");
  if (const size_t n = j["closable_parts"]; n) s += "; --close-holes (the default) closes " + std::to_string(n);
  s += "\n" + extent_text(j["extent"]);
  s += "warnings: " + std::to_string(j["warnings"].size()) +
       (j["warnings"].empty() ? "\n" : " (volskin info without --summary lists them)\n");
  return s;
}

}  // namespace

std::string describe(const Character& ch, const Topology& topo, bool exact, InfoFormat format) {
  const json j = gather(ch, topo, exact);
  switch (format) {
    case InfoFormat::Json: return j.dump(1) + "\n";
    case InfoFormat::Summary: return summary(j);
    default: return text(j);
  }
}

}  // namespace volskin
