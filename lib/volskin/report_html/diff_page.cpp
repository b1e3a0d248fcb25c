// The diff page (volskin/html_report.h): verdict, per-frame distance against
// the tolerance, the worst frame with A and B overlaid.
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/file_util.h"
#include "diff/diff_side.h"
#include "report_html/html_page.h"
#include "report_html/svg_plot.h"
#include "volskin/html_report.h"
#include "volskin/version.h"

namespace volskin {
namespace {

std::string plots(const DiffResult& r, const DiffOptions& o) {
  Plot dist{"distance", "Largest vertex distance per frame (B - A)", "distance (scene units)", 1, {}, {}};
  Plot vol{"volume", "Relative volume difference per frame ((V_B - V_A) / |V_A|)", "volume difference", 1, {}, {}};
  PlotSeries max{"max distance", "#b2182b", false, {}}, rms{"rms distance", "#ef8a62", false, {}},
      allowed{"allowed", "#444", true, {}}, dv{"volume difference", "#2166ac", false, {}},
      tv{"+/- tolerance", "#444", true, {}}, tvn{"", "#444", true, {}};
  for (const FrameDiff& f : r.frames) {
    dist.x.push_back(double(f.frame));
    max.values.push_back(f.max_distance), rms.values.push_back(f.rms_distance), allowed.values.push_back(f.allowed_distance);
    dv.values.push_back(f.volume_difference), tv.values.push_back(o.tolerance_volume), tvn.values.push_back(-o.tolerance_volume);
  }
  vol.x = dist.x;
  dist.series = {max, rms, allowed};
  vol.series = {dv, tv, tvn};
  std::string out = "<h2 id=\"plots\">Per frame</h2>\n";
  if (r.positions_compared) out += svg_plot(dist);
  else out += "<p>Positions not compared: " + html_escape(r.not_compared) + ".</p>\n";
  if (r.volumes_compared) out += svg_plot(vol);
  return out;
}

std::string frames_table(const DiffResult& r) {
  std::string out = "<details><summary>Every frame</summary>\n<table class=\"frames\">\n<tr><th>frame</th><th>max "
                    "distance</th><th>allowed</th><th>rms</th><th>volume difference</th><th>drift difference</th>"
                    "<th>problem</th></tr>\n";
  for (const FrameDiff& f : r.frames)
    out += "<tr id=\"frame-" + std::to_string(f.frame) + "\"><td>" + std::to_string(f.frame) + "</td><td class=\"num\">" +
           html_number(f.max_distance) + "</td><td class=\"num\">" + html_number(f.allowed_distance) + "</td><td class=\"num\">" +
           html_number(f.rms_distance) + "</td><td class=\"num\">" + html_number(f.volume_difference) + "</td><td class=\"num\">" +
           html_number(f.drift_difference) + "</td><td>" + html_escape(f.problem) + "</td></tr>\n";
  return out + "</table>\n</details>\n";
}

std::string header(const DiffResult& r, const DiffOptions& o, const std::string& a, const std::string& b) {
  std::string out = "<h1>volskin diff report</h1>\n<p class=\"verdict " + std::string(r.within_tolerance ? "ok" : "bad") +
                    "\" id=\"verdict\">" + (r.within_tolerance ? "within tolerance" : "DIFFERENT") + "</p>\n";
  if (!r.differences.empty()) {
    out += "<ul id=\"differences\">\n";
    for (const std::string& d : r.differences) out += "<li>differs: " + html_escape(d) + "</li>\n";
    out += "</ul>\n";
  }
  std::vector<std::pair<std::string, std::string>> facts = {
      {"A", a + " (" + r.a_kind + ")"}, {"B", b + " (" + r.b_kind + ")"},
      {"frames compared", std::to_string(r.frames.size())},
      {"tolerances", "position " + html_number(o.tolerance_position) +
                         (o.tolerance_position_relative > 0 ? " or " + html_number(o.tolerance_position_relative) + " x extent" : "") +
                         ", volume " + html_number(o.tolerance_volume) + " relative"},
      {"extent of A's frames", html_number(r.max_extent)}, {"volskin", kVersion}};
  out += facts_table(facts);
  if (r.frames.empty()) return out;
  const FrameDiff& w = r.frames[r.worst_frame];
  return out + "<p id=\"worst\">Worst frame: <a href=\"#frame-" + std::to_string(w.frame) + "\">" +
         std::to_string(w.frame) + "</a>: max distance " + html_number(w.max_distance) + " (allowed " +
         html_number(w.allowed_distance) + "), volume difference " + html_number(w.volume_difference) +
         (w.problem.empty() ? "" : ", " + html_escape(w.problem)) + "</p>\n";
}

// The worst frame of both sides, when both have it with the same vertex count.
ViewerData worst_frame(const DiffResult& r, const std::string& a, const std::string& b) {
  ViewerData v;
  if (r.frames.empty() || !r.positions_compared) return v;
  const size_t k = r.frames[r.worst_frame].frame;
  const Side sa = open_side(a), sb = open_side(b);
  if (!sa.geometry || !sb.geometry) return v;
  const ObjMesh ma = sa.geometry->read(k), mb = sb.geometry->read(k);
  if (ma.positions.size() != mb.positions.size() || ma.positions.empty()) return v;
  v.left_label = "A (wireframe) and B (coloured by distance), frame " + std::to_string(k);
  v.right_label = std::string(1, 'B');
  v.colour_label = "|B - A|, scene units:";
  v.overlay = true;
  v.vertices = uint32_t(mb.positions.size() / 3);
  v.triangles = mb.triangles;
  v.frames = {k};
  const auto row = sb.report.find(k);
  v.times = {row != sb.report.end() ? row->second.time : 0.0};
  v.left.emplace_back(ma.positions.begin(), ma.positions.end());
  v.right.emplace_back(mb.positions.begin(), mb.positions.end());
  return v;
}

}  // namespace

std::string diff_report_html(const DiffResult& r, const DiffOptions& o, const std::string& a, const std::string& b) {
  return html_page("volskin diff: " + a + " vs " + b, header(r, o, a, b) + plots(r, o), worst_frame(r, a, b),
                   frames_table(r));
}

void write_diff_report(const std::string& path, const DiffResult& r, const DiffOptions& o, const std::string& a,
                       const std::string& b) {
  write_file_atomic(path, diff_report_html(r, o, a, b));
}

}  // namespace volskin
