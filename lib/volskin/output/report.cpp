#include "volskin/report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <map>
#include <string_view>

#include "core/strings.h"
#include "volskin/errors.h"
#include "core/file_util.h"
#include "core/float_format.h"

namespace volskin {

namespace {

// The columns before exact_method, which reports of earlier versions end with.
constexpr const char* kNumericColumns =
    "frame,time,rest_volume,target_volume,skinned_volume,corrected_volume,skinned_drift,"
    "corrected_drift,exact_volume,exact_drift,max_displacement,rms_displacement";
constexpr const char* kMethodNames[] = {"", "fast", "fast+cgal", "cgal"};  // ExactMethod order

}  // namespace

const char* report_header() {
  static const std::string header = std::string(kNumericColumns) + ",exact_method";
  return header.c_str();
}

const char* quality_header() {
  return "share,idle,roughness,tangential,inversions,new_inversions,pop,max_displacement_ratio,misplaced,"
         "self_intersections,new_inversions_base";
}

std::string format_report(const std::vector<FrameRow>& rows) {
  const bool quality = std::any_of(rows.begin(), rows.end(), [](const FrameRow& r) { return r.has_quality; });
  std::string s = report_header();
  if (quality) s += std::string(",") + quality_header();
  s += '\n';
  for (const FrameRow& r : rows) {
    s += std::to_string(r.frame);
    for (double x : {r.time, r.rest_volume, r.target_volume, r.skinned_volume, r.corrected_volume,
                     r.skinned_drift, r.corrected_drift, r.exact_volume, r.exact_drift,
                     r.max_displacement, r.rms_displacement}) {
      s += ',';
      append_optional(s, x);
    }
    s += ',';
    s += kMethodNames[size_t(r.exact_method)];
    if (quality) {
      const QualityRow& q = r.quality;
      for (double x : {q.share, q.idle, q.roughness, q.tangential, q.inversions, q.new_inversions, q.pop,
                       q.max_displacement_ratio, q.misplaced, q.self_intersections, q.new_inversions_base}) {
        s += ',';
        if (r.has_quality) append_optional(s, x);
      }
    }
    s += '\n';
  }
  return s;
}

namespace {

// V / V_target - 1 as CSV text; empty where the target is 0.
std::string drift(double v, double target) {
  std::string s;
  if (target != 0) append_double(s, v / target - 1);
  return s;
}

}  // namespace

std::string format_component_report(const std::vector<double>& times, const Topology& topo,
                                    const std::vector<ComponentRow>& rows, size_t first_frame) {
  std::string s =
      "frame,time,component,label,target_volume,skinned_volume,corrected_volume,skinned_drift,corrected_drift,"
      "exact_volume,exact_drift,max_displacement,rms_displacement\n";
  const size_t nc = topo.closed_components.size();
  for (size_t k = 0; k < times.size(); ++k)
    for (size_t i = 0; i < nc; ++i) {
      const ComponentRow& r = rows[k * nc + i];
      s += std::to_string(first_frame + k) + ',';
      append_double(s, times[k]);
      s += ',' + std::to_string(topo.closed_components[i]) + ',' +
           csv_quoted(topo.components[topo.closed_components[i]].label) + ',';
      for (double x : {r.target, r.skinned, r.corrected}) {
        append_double(s, x);
        s += ',';
      }
      s += drift(r.skinned, r.target) + ',' + drift(r.corrected, r.target) + ',';
      append_optional(s, r.exact);
      s += ',' + (std::isnan(r.exact) ? std::string() : drift(r.exact, r.target)) + ',';
      append_double(s, r.max_displacement);
      s += ',';
      append_double(s, r.vertices ? std::sqrt(r.sum_sq_displacement / r.vertices) : 0.0);
      s += '\n';
    }
  return s;
}

namespace {

// The columns read_report fills, in FrameRow order. Found by name in the
// header, so that a report with more columns still reads.
constexpr const char* kReadColumns[12] = {"frame",          "time",          "rest_volume",     "target_volume",
                                          "skinned_volume", "corrected_volume", "skinned_drift", "corrected_drift",
                                          "exact_volume",   "exact_drift",   "max_displacement", "rms_displacement"};

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t from = 0;
  for (size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      fields.push_back(line.substr(from, i - from));
      from = i + 1;
    }
  return fields;
}

struct ReportParser {
  const std::string& path;
  size_t line = 0;
  size_t columns = 0;
  size_t column_of[12] = {};
  size_t method_column = SIZE_MAX;  // SIZE_MAX: a report of a volskin before the exact_method column

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path, "line " + std::to_string(line), what);
  }
  void header(std::string_view text) {
    const std::vector<std::string_view> names = split_fields(text);
    columns = names.size();
    for (size_t c = 0; c < 12; ++c) {
      size_t found = 0;
      for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == kReadColumns[c]) column_of[c] = i, ++found;
      if (found != 1)
        fail(std::string("not a volskin volume report header (column '") + kReadColumns[c] +
             (found ? "' appears twice)" : "' is missing)"));
    }
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == "exact_method") method_column = i;
  }
  // A finite number; an empty field is NaN ("not computed") where `optional`.
  double value(std::string_view f, size_t c, bool optional) const {
    const std::string name = kReadColumns[c];
    if (f.empty()) {
      if (!optional) fail(name + " is empty");
      return NAN;
    }
    double x;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), x);
    if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(x))
      fail(name + " '" + std::string(f.substr(0, 24)) + "' is not a finite number");
    return x;
  }
  size_t frame_index(std::string_view f) const {
    size_t k = 0;
    const auto r = std::from_chars(f.data(), f.data() + f.size(), k);
    if (f.empty() || f.size() > 12 || r.ec != std::errc() || r.ptr != f.data() + f.size())
      fail("frame '" + std::string(f.substr(0, 24)) + "' is not a frame number");
    return k;
  }
  FrameRow row(std::string_view text) const {
    const std::vector<std::string_view> f = split_fields(text);
    if (f.size() != columns)
      fail("expected " + std::to_string(columns) + " fields, found " + std::to_string(f.size()));
    double v[12];
    for (size_t c = 1; c < 12; ++c) v[c] = value(f[column_of[c]], c, c != 1);
    FrameRow r;
    r.frame = frame_index(f[column_of[0]]);
    r.time = v[1], r.rest_volume = v[2], r.target_volume = v[3], r.skinned_volume = v[4];
    r.corrected_volume = v[5], r.skinned_drift = v[6], r.corrected_drift = v[7];
    r.exact_volume = v[8], r.exact_drift = v[9], r.max_displacement = v[10], r.rms_displacement = v[11];
    if (method_column == SIZE_MAX) r.exact_method = std::isnan(r.exact_volume) ? ExactMethod::None : ExactMethod::Cgal;
    else r.exact_method = method(f[method_column]);
    return r;
  }
  ExactMethod method(std::string_view f) const {
    for (size_t i = 0; i < std::size(kMethodNames); ++i)
      if (f == kMethodNames[i]) return ExactMethod(i);
    fail("exact_method '" + std::string(f.substr(0, 24)) + "' is not one of fast, fast+cgal, cgal or empty");
  }
};

}  // namespace

std::vector<FrameRow> read_report(const std::string& path) {
  const std::string text = read_file(path);
  ReportParser ps{path};
  if (text.empty()) throw InputError(path, "", "empty file: not a volskin volume report");
  std::vector<FrameRow> rows;
  std::map<size_t, size_t> line_of_frame;
  size_t from = 0;
  while (from < text.size()) {
    size_t to = text.find('\n', from);
    if (to == std::string::npos) to = text.size();
    std::string_view line(text.data() + from, to - from);
    from = to + 1;
    ++ps.line;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (ps.line == 1) {
      ps.header(line);
      continue;
    }
    if (line.empty()) continue;
    rows.push_back(ps.row(line));
    const auto [it, fresh] = line_of_frame.emplace(rows.back().frame, ps.line);
    if (!fresh) ps.fail("frame " + std::to_string(rows.back().frame) + " again (first on line " + std::to_string(it->second) + ")");
  }
  return rows;
}

}  // namespace volskin
