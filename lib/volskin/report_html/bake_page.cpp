// The bake page (volskin/html_report.h): summary, drift plot (per part on
// demand), shape measures with their worst frames, the viewer (plain LBS |
// corrected), options, the input's summary, warnings, timings.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <filesystem>

#include "core/file_util.h"
#include "output/bake_folder.h"
#include "report_html/bake_data.h"
#include "report_html/html_page.h"
#include "report_html/svg_plot.h"
#include "volskin/info.h"
#include "volskin/topology.h"
#include "volskin/version.h"

namespace fs = std::filesystem;

namespace volskin {
namespace {

double max_abs(const std::vector<double>& v) {
  double m = NAN;
  for (double x : v)
    if (std::isfinite(x)) m = std::isnan(m) ? std::abs(x) : std::max(m, std::abs(x));
  return m;
}

template <class F>
std::vector<double> column(const std::vector<FrameRow>& rows, F f) {
  std::vector<double> out;
  for (const FrameRow& r : rows) out.push_back(f(r));
  return out;
}

std::string drift_plot(const BakeData& d, const std::vector<double>& x) {
  Plot p{"drift-plot", "Volume drift per frame (V / V_target - 1)", "drift (%)", 100, x, {}};
  p.series.push_back({"base skinning", "#e08214", false, column(d.rows, [](auto& r) { return r.skinned_drift; })});
  if (!d.plain_drift.empty()) p.series.push_back({"plain LBS", "#555", true, d.plain_drift});
  p.series.push_back({"corrected", "#2166ac", false, column(d.rows, [](auto& r) { return r.corrected_drift; })});
  p.series.push_back({"exact (oracle)", "#1b7837", true, column(d.rows, [](auto& r) { return r.exact_drift; })});
  std::string out = "<h2 id=\"drift\">Drift</h2>\n" + svg_plot(p);
  if (!d.plain_note.empty()) out += "<p>" + html_escape(d.plain_note) + ".</p>\n";
  if (d.parts.empty()) return out;
  out += "<details id=\"parts\"><summary>Per part (" + std::to_string(d.parts.size()) + " closed parts)</summary>\n";
  for (size_t i = 0; i < d.parts.size() && i < 64; ++i) {
    const PartSeries& s = d.parts[i];
    Plot pp{"drift-part-" + std::to_string(i), s.label, "drift (%)", 100, x, {}};
    pp.series = {{"plain LBS", "#777", true, s.plain}, {"corrected", "#2166ac", false, s.corrected}};
    out += svg_plot(pp);
  }
  return out + "</details>\n";
}

std::string frame_link(size_t k) { return "<a href=\"#frame-" + std::to_string(k) + "\">" + std::to_string(k) + "</a>"; }

std::string quality_section(const BakeData& d) {
  if (!d.has_quality) return "<h2 id=\"quality\">Shape measures</h2>\n<p>Not measured (bake --quality).</p>\n";
  static const char* const names[11] = {"share", "idle", "roughness", "tangential", "inversions", "new_inversions",
                                        "pop", "max_displacement_ratio", "misplaced", "self_intersections",
                                        "new_inversions_base"};
  auto value = [](const QualityRow& q, int m) {
    const double v[11] = {q.share, q.idle, q.roughness, q.tangential, q.inversions, q.new_inversions, q.pop,
                          q.max_displacement_ratio, q.misplaced, q.self_intersections, q.new_inversions_base};
    return v[m];
  };
  std::string out = "<h2 id=\"quality\">Shape measures (--quality; docs/QUALITY.md)</h2>\n<table>\n"
                    "<tr><th>measure</th><th>worst frame (largest |value|)</th><th>value</th></tr>\n";
  for (int m = 0; m < 11; ++m) {
    size_t worst = SIZE_MAX;
    for (size_t i = 0; i < d.rows.size(); ++i) {
      const double v = value(d.rows[i].quality, m);
      if (std::isfinite(v) && (worst == SIZE_MAX || std::abs(v) > std::abs(value(d.rows[worst].quality, m)))) worst = i;
    }
    out += std::string("<tr><td>") + names[m] + "</td><td>" +
           (worst == SIZE_MAX ? "-" : frame_link(d.rows[worst].frame)) + "</td><td class=\"num\">" +
           (worst == SIZE_MAX ? "-" : html_number(value(d.rows[worst].quality, m))) + "</td></tr>\n";
  }
  out += "</table>\n<details><summary>Every frame</summary>\n<table class=\"frames\">\n<tr><th>frame</th>";
  for (const char* n : names) out += std::string("<th>") + n + "</th>";
  out += "</tr>\n";
  for (const FrameRow& r : d.rows) {
    out += "<tr id=\"frame-" + std::to_string(r.frame) + "\"><td>" + std::to_string(r.frame) + "</td>";
    for (int m = 0; m < 11; ++m) out += "<td class=\"num\">" + html_number(value(r.quality, m)) + "</td>";
    out += "</tr>\n";
  }
  return out + "</table>\n</details>\n";
}

std::string header_section(const BakeReportInput& in, const BakeData& d) {
  std::string out = "<h1>volskin bake report</h1>\n";
  if (in.summary && !in.summary->verdict.empty()) out += "<p class=\"verdict ok\">" + html_escape(in.summary->verdict) + "</p>\n";
  const std::vector<double> corrected = column(d.rows, [](auto& r) { return r.corrected_drift; });
  std::vector<std::pair<std::string, std::string>> facts = {
      {"bake folder", in.bake_dir},
      {"frames", std::to_string(d.rows.size()) + " (" + std::to_string(d.rows.front().frame) + " to " +
                     std::to_string(d.rows.back().frame) + ")"},
      {"output", d.geometry.empty() ? "no frames (report only)" : d.geometry},
      {"max |drift| plain LBS", d.plain_drift.empty() ? "-" : html_number(100 * max_abs(d.plain_drift), "%.4g %%")},
      {"max |drift| base skinning", html_number(100 * max_abs(column(d.rows, [](auto& r) { return r.skinned_drift; })), "%.4g %%")},
      {"max |drift| corrected", html_number(100 * max_abs(corrected), "%.4g %%")},
      {"max |drift| exact", html_number(100 * max_abs(column(d.rows, [](auto& r) { return r.exact_drift; })), "%.4g %%")},
      {"volskin", kVersion}};
  return out + facts_table(facts);
}

std::string run_section(const BakeReportInput& in) {
  std::string out = "<h2 id=\"options\">Options</h2>\n";
  out += in.options.empty() ? "<p>Not recorded in the bake folder (bake --html records them).</p>\n" : facts_table(in.options);
  out += "<h2 id=\"input\">Input</h2>\n";
  if (in.character) {
    const Topology topo = build_topology(*in.character, {.close_holes = in.close_holes});
    out += "<pre>" + html_escape(describe(*in.character, topo, false, InfoFormat::Summary)) + "</pre>\n";
  } else {
    out += "<p>Not given (volskin report --input CHARACTER).</p>\n";
  }
  out += "<h2 id=\"warnings\">Warnings</h2>\n";
  if (!in.summary) return out + "<p>Not recorded in the bake folder (bake --html records them).</p>\n";
  if (in.summary->warnings.empty()) out += "<p>None.</p>\n";
  else {
    out += "<ul>\n";
    for (const std::string& w : in.summary->warnings) out += "<li>" + html_escape(w) + "</li>\n";
    out += "</ul>\n";
  }
  const BakeSummary& s = *in.summary;
  return out + "<h2 id=\"timings\">Timings</h2>\n" +
         facts_table({{"bake", html_number(s.seconds, "%.3f s")},
                      {"exact volumes", html_number(s.exact_seconds, "%.3f s")},
                      {"of which the CGAL check", html_number(s.cgal_check_seconds, "%.3f s")}});
}

}  // namespace

std::string bake_report_html(const BakeReportInput& in) {
  BakeData d = gather_bake_data(in);
  std::vector<double> x;
  for (const FrameRow& r : d.rows) x.push_back(double(r.frame));
  d.viewer.left_label = d.plain_note.empty() ? "plain LBS" : "corrected (no plain LBS)";
  d.viewer.right_label = d.viewer.vat              ? "corrected (positions.exr looked up in a vertex shader)"
                         : !d.viewer.rig_glb.empty() ? "corrected (the rig, played by three.js: skin and morph targets)"
                                                     : "corrected (" + d.geometry + ")";
  d.viewer.colour_label = "|u| = |corrected - plain LBS|, scene units:";
  const std::string before = header_section(in, d) + drift_plot(d, x);
  return html_page("volskin report: " + in.bake_dir, before, d.viewer, quality_section(d) + run_section(in));
}

void write_bake_report(const std::string& path, const BakeReportInput& input) {
  const std::string html = bake_report_html(input);
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (input.bake_dir.empty() || !fs::equivalent(parent, input.bake_dir, ec)) return write_file_atomic(path, html);
  OutputDirLock lock(input.bake_dir);  // in the bake folder: recorded as volskin's
  lock.track();
  write_file_atomic(path, html);
}

}  // namespace volskin
