#include "volskin/report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <iterator>
#include <sstream>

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
  return "share,idle,roughness,tangential,inversions,new_inversions,pop,max_displacement_ratio";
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
                       q.max_displacement_ratio}) {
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
                                    const std::vector<ComponentRow>& rows) {
  std::string s =
      "frame,time,component,label,target_volume,skinned_volume,corrected_volume,skinned_drift,corrected_drift,"
      "exact_volume,exact_drift,max_displacement,rms_displacement\n";
  const size_t nc = topo.closed_components.size();
  for (size_t k = 0; k < times.size(); ++k)
    for (size_t i = 0; i < nc; ++i) {
      const ComponentRow& r = rows[k * nc + i];
      s += std::to_string(k) + ',';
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

// Parses the 12 numeric fields at the start of `line` (empty: NaN); returns
// what follows the 12th field (npos-like nullptr when the line ends there).
const char* parse_numbers(const std::string& line, const std::string& path, size_t n, double* f) {
  size_t field = 0;
  const char* p = line.data();
  const char* end = p + line.size();
  const char* rest = nullptr;
  while (field < 12) {
    const char* comma = p;
    while (comma < end && *comma != ',') ++comma;
    if (comma == p) f[field] = NAN;
    else {
      const auto r = std::from_chars(p, comma, f[field]);
      if (r.ec != std::errc() || r.ptr != comma)
        throw InputError(path, "line " + std::to_string(n), "field " + std::to_string(field + 1) + " is not a number");
    }
    ++field;
    if (comma == end) break;
    p = comma + 1;
    if (field == 12) rest = p;
  }
  if (field != 12) throw InputError(path, "line " + std::to_string(n), "expected 12 fields");
  return rest;
}

ExactMethod parse_method(const char* rest, const std::string& line, const std::string& path, size_t n) {
  // The quality columns, when present, follow (they are not read back).
  const char* end = line.data() + line.size();
  const std::string name = rest ? std::string(rest, std::find(rest, end, ',')) : "(missing)";
  for (size_t i = 0; i < std::size(kMethodNames); ++i)
    if (rest && name == kMethodNames[i]) return ExactMethod(i);
  throw InputError(path, "line " + std::to_string(n), "field 13 (exact_method) is '" + name +
                                                          "', not one of fast, fast+cgal, cgal or empty");
}

}  // namespace

std::vector<FrameRow> read_report(const std::string& path) {
  const std::string text = read_file(path);
  std::istringstream in(text);
  std::string line;
  size_t n = 0;
  bool with_method = true;  // false: a report of a volskin before the exact_method column
  std::vector<FrameRow> rows;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1) {
      // Optional columns (bake --quality) may follow the exact_method column.
      const std::string with_quality = std::string(report_header()) + "," + quality_header();
      with_method = line == report_header() || line == with_quality;
      if (!with_method && line != kNumericColumns)
        throw InputError(path, "line 1", "not a volskin volume report header");
      continue;
    }
    if (line.empty()) continue;
    double f[12];
    const char* rest = parse_numbers(line, path, n, f);
    FrameRow r;
    r.frame = size_t(f[0]);
    r.time = f[1], r.rest_volume = f[2], r.target_volume = f[3], r.skinned_volume = f[4];
    r.corrected_volume = f[5], r.skinned_drift = f[6], r.corrected_drift = f[7];
    r.exact_volume = f[8], r.exact_drift = f[9], r.max_displacement = f[10], r.rms_displacement = f[11];
    if (with_method) r.exact_method = parse_method(rest, line, path, n);
    else if (rest) throw InputError(path, "line " + std::to_string(n), "expected 12 fields");
    else r.exact_method = std::isnan(r.exact_volume) ? ExactMethod::None : ExactMethod::Cgal;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace volskin
