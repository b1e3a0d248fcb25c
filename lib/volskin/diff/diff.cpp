#include "volskin/diff.h"

#include <algorithm>
#include <map>
#include <memory>

#include "core/file_util.h"
#include "core/float_format.h"
#include "core/frame_list.h"
#include "core/strings.h"
#include "diff/diff_side.h"
#include "formats/vat/vat_reader.h"
#include "output/frame_reader.h"
#include "volskin/errors.h"
#include "volskin/report.h"

namespace volskin {
namespace {

const FrameRow* row_for(const Side& s, size_t k) {
  const auto it = s.report.find(k);
  return it == s.report.end() ? nullptr : &it->second;
}

// The volume a report row stands for: the exact one when it was computed;
// none where the drift is undefined (no closed part: the sums are 0).
double row_volume(const FrameRow& r) {
  if (std::isnan(r.corrected_drift) && std::isnan(r.exact_drift)) return NAN;
  return std::isnan(r.exact_volume) ? r.corrected_volume : r.exact_volume;
}
double row_drift(const FrameRow& r) { return std::isnan(r.exact_drift) ? r.corrected_drift : r.exact_drift; }

std::string side_kind(const Side& s) { return s.geometry ? s.geometry->describe() : "report"; }

// The diagonal of the bounding box of a frame's positions.
double extent_of(const std::vector<double>& p) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < p.size(); ++i) lo[i % 3] = std::min(lo[i % 3], p[i]), hi[i % 3] = std::max(hi[i % 3], p[i]);
  if (p.empty()) return 0;
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// Max and RMS vertex distance of two frames with the same vertices and
// triangles; otherwise d.problem says what differs. NaN coordinates give a
// NaN distance (which never passes).
void compare_geometry(const ObjMesh& ma, const ObjMesh& mb, FrameDiff& d) {
  if (ma.positions.size() != mb.positions.size()) {
    d.problem = "vertex count differs: " + std::to_string(ma.positions.size() / 3) + " vs " +
                std::to_string(mb.positions.size() / 3);
    return;
  }
  if (ma.triangles != mb.triangles) {
    d.problem = "topology differs (" + std::to_string(ma.triangles.size() / 3) + " vs " +
                std::to_string(mb.triangles.size() / 3) + " triangles)";
    return;
  }
  double mx = 0, sq = 0;
  bool finite = true;
  for (size_t i = 0; i < ma.positions.size(); i += 3) {
    const double dx = mb.positions[i] - ma.positions[i], dy = mb.positions[i + 1] - ma.positions[i + 1],
                 dz = mb.positions[i + 2] - ma.positions[i + 2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    finite &= std::isfinite(d2);
    mx = std::max(mx, d2);
    sq += d2;
  }
  d.max_distance = finite ? std::sqrt(mx) : NAN;
  d.rms_distance = ma.positions.empty() ? 0 : std::sqrt(sq / double(ma.positions.size() / 3));
}

std::string g3(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// Frames that share a kind of difference, so that each kind is one line.
struct Classes {
  std::map<std::string, std::vector<size_t>> problems;  // structural, by text
  std::vector<size_t> positions, volumes, one_sided;
  double worst_position = -1, worst_allowed = 0, worst_volume = -1;
  size_t worst_position_frame = 0, worst_volume_frame = 0;

  void add(const FrameDiff& d, const DiffOptions& opt, bool geometry) {
    if (!d.problem.empty()) {
      problems[d.problem].push_back(d.frame);
      return;
    }
    if (geometry && !(d.max_distance <= d.allowed_distance)) {
      positions.push_back(d.frame);
      const double m = std::isnan(d.max_distance) ? INFINITY : d.max_distance;
      if (m > worst_position) worst_position = m, worst_allowed = d.allowed_distance, worst_position_frame = d.frame;
    }
    if (std::isnan(d.volume_a) != std::isnan(d.volume_b)) one_sided.push_back(d.frame);
    else if (!std::isnan(d.volume_a) && !(std::abs(d.volume_difference) <= opt.tolerance_volume)) {
      volumes.push_back(d.frame);
      const double v = std::isnan(d.volume_difference) ? INFINITY : std::abs(d.volume_difference);
      if (v > worst_volume) worst_volume = v, worst_volume_frame = d.frame;
    }
  }
  void report(const DiffOptions& opt, std::vector<std::string>& out) const {
    for (const auto& [text, ks] : problems) out.push_back(text + " in " + frame_list(ks));
    if (!positions.empty())
      out.push_back("positions differ beyond tolerance in " + frame_list(positions) + " (worst: frame " +
                    std::to_string(worst_position_frame) + ", max distance " +
                    (std::isinf(worst_position) ? std::string("not finite") : g3(worst_position)) + " > " +
                    g3(worst_allowed) + ")");
    if (!volumes.empty())
      out.push_back("volumes differ beyond tolerance in " + frame_list(volumes) + " (worst: frame " +
                    std::to_string(worst_volume_frame) + ", relative " +
                    (std::isinf(worst_volume) ? std::string("not finite") : g3(worst_volume)) + " > " +
                    g3(opt.tolerance_volume) + ")");
    if (!one_sided.empty()) out.push_back("volume defined on one side only in " + frame_list(one_sided));
  }
};

struct Comparison {
  const Side& a;
  const Side& b;
  const DiffOptions& opt;
  bool geometry, reports;
  DiffResult& result;

  std::vector<size_t> frames_of(const Side& s) const {
    if (geometry) return s.geometry->frames();
    std::vector<size_t> ks;
    for (const auto& [k, r] : s.report) ks.push_back(k);
    return ks;
  }

  // Both sides record a time for every frame: their reports.
  bool times_known(const std::vector<size_t>& ka, const std::vector<size_t>& kb) const {
    if (!a.has_report || !b.has_report) return false;
    for (const auto& [s, ks] : {std::pair{&a, &ka}, std::pair{&b, &kb}})
      for (size_t k : *ks)
        if (!row_for(*s, k) || !std::isfinite(row_for(*s, k)->time)) return false;
    return true;
  }

  // Pairs (A's frame, B's frame) at equal times, increasing; the others in only_a / only_b.
  std::vector<std::pair<size_t, size_t>> pair_by_time(const std::vector<size_t>& ka, const std::vector<size_t>& kb,
                                                      std::vector<size_t>& only_a, std::vector<size_t>& only_b) const {
    constexpr double kSameTime = 1e-6;  // seconds: frame steps are at least 1e-4 s (fps <= 10000)
    std::vector<std::pair<size_t, size_t>> both;
    size_t i = 0, j = 0;
    while (i < ka.size() || j < kb.size()) {
      const double ta = i < ka.size() ? row_for(a, ka[i])->time : INFINITY;
      const double tb = j < kb.size() ? row_for(b, kb[j])->time : INFINITY;
      if (std::abs(ta - tb) <= kSameTime) both.push_back({ka[i++], kb[j++]});
      else if (ta < tb) only_a.push_back(ka[i++]);
      else only_b.push_back(kb[j++]);
    }
    return both;
  }

  // The frame step of a side, for the message: the median interval of its frames' times.
  double step_of(const Side& s, const std::vector<size_t>& ks) const {
    std::vector<double> dt;
    for (size_t i = 1; i < ks.size(); ++i) dt.push_back(row_for(s, ks[i])->time - row_for(s, ks[i - 1])->time);
    if (dt.empty()) return NAN;
    std::nth_element(dt.begin(), dt.begin() + long(dt.size() / 2), dt.end());
    return dt[dt.size() / 2];
  }

  // The frames both sides have (by time when both record times, else by
  // index); the others are differences.
  std::vector<std::pair<size_t, size_t>> pair_frames() {
    const std::vector<size_t> ka = frames_of(a), kb = frames_of(b);
    std::vector<size_t> only_a, only_b;
    std::vector<std::pair<size_t, size_t>> both;
    result.paired_by_time = times_known(ka, kb);
    if (result.paired_by_time) {
      both = pair_by_time(ka, kb, only_a, only_b);
      result.pairing = "by time, as both sides record frame times";
    } else {
      std::vector<size_t> common;
      std::set_intersection(ka.begin(), ka.end(), kb.begin(), kb.end(), std::back_inserter(common));
      std::set_difference(ka.begin(), ka.end(), kb.begin(), kb.end(), std::back_inserter(only_a));
      std::set_difference(kb.begin(), kb.end(), ka.begin(), ka.end(), std::back_inserter(only_b));
      for (size_t k : common) both.push_back({k, k});
      result.pairing = std::string("by index, as ") + (a.has_report ? "B" : "A") + " records no frame times";
    }
    if (ka.size() != kb.size())
      result.differences.push_back("frame count differs: " + std::to_string(ka.size()) + " vs " + std::to_string(kb.size()));
    const double sa = result.paired_by_time ? step_of(a, ka) : NAN, sb = result.paired_by_time ? step_of(b, kb) : NAN;
    if (std::abs(sa - sb) > 1e-6)
      result.differences.push_back("frame times differ: A every " + g3(sa) + " s (" + g3(1 / sa) + " fps), B every " +
                                   g3(sb) + " s (" + g3(1 / sb) + " fps); compared at the " +
                                   std::to_string(both.size()) + " common times");
    const char* at = result.paired_by_time ? ", at times the other has not" : "";
    if (!only_a.empty()) result.differences.push_back(frame_list(only_a) + " only in A (" + a.path + ")" + at);
    if (!only_b.empty()) result.differences.push_back(frame_list(only_b) + " only in B (" + b.path + ")" + at);
    return both;
  }

  FrameDiff compare(size_t k, size_t kb) const {
    FrameDiff d;
    d.frame = k, d.frame_b = kb;
    if (result.paired_by_time) d.time = row_for(a, k)->time;
    if (geometry) {
      const ObjMesh ma = a.geometry->read(k), mb = b.geometry->read(kb);
      compare_geometry(ma, mb, d);
      d.extent = extent_of(ma.positions);
      d.allowed_distance = std::max(opt.tolerance_position, opt.tolerance_position_relative * d.extent);
      if (d.problem.empty() && !reports) {
        d.volume_a = frame_volume(ma);
        d.volume_b = frame_volume(mb);
      }
    }
    const FrameRow* ra = reports ? row_for(a, k) : nullptr;
    const FrameRow* rb = reports ? row_for(b, kb) : nullptr;
    if (ra && rb) {
      d.volume_a = row_volume(*ra), d.volume_b = row_volume(*rb);
      d.drift_a = row_drift(*ra), d.drift_b = row_drift(*rb);
      d.drift_difference = d.drift_b - d.drift_a;
    }
    if (!std::isnan(d.volume_a) && !std::isnan(d.volume_b))
      d.volume_difference = d.volume_a != 0 ? (d.volume_b - d.volume_a) / std::abs(d.volume_a) : d.volume_b - d.volume_a;
    return d;
  }
};

void check_option(const char* name, double x) {
  if (!std::isfinite(x) || x < 0) throw OptionError(name, "must be a finite number >= 0");
}

}  // namespace

void validate(const DiffOptions& opt) {
  check_option("tolerance_position", opt.tolerance_position);
  check_option("tolerance_position_relative", opt.tolerance_position_relative);
  check_option("tolerance_volume", opt.tolerance_volume);
}

void check_diff_input(const std::string& path) { (void)open_side(path); }

DiffResult diff_bakes(const std::string& a_path, const std::string& b_path, const DiffOptions& opt) {
  validate(opt);
  const Side a = open_side(a_path), b = open_side(b_path);
  DiffResult result;
  Comparison cmp{a, b, opt, a.geometry && b.geometry, a.has_report && b.has_report, result};
  if (!cmp.geometry && !cmp.reports)
    throw InputError(a_path, "", "nothing to compare with " + b_path + " (one side has only frames, the other only a report)");
  result.a_kind = side_kind(a), result.b_kind = side_kind(b);
  result.positions_compared = cmp.geometry;
  if (!cmp.geometry)
    result.not_compared = !a.geometry && !b.geometry ? "both are reports" : std::string(a.geometry ? "B" : "A") + " is a report alone";
  for (const Side* s : {&a, &b})
    for (const std::string& p : s->problems) result.differences.push_back(p);
  Classes classes;
  double worst_distance = -1, worst_volume = -1;
  for (const auto& [k, kb] : cmp.pair_frames()) {
    const FrameDiff d = cmp.compare(k, kb);
    classes.add(d, opt, cmp.geometry);
    result.volumes_compared |= !std::isnan(d.volume_difference);
    if (!std::isnan(d.extent)) result.max_extent = std::isnan(result.max_extent) ? d.extent : std::max(result.max_extent, d.extent);
    const double dist = std::isnan(d.max_distance) ? -1 : d.max_distance;
    const double vol = std::isnan(d.volume_difference) ? -1 : std::abs(d.volume_difference);
    if (dist > worst_distance || (dist == worst_distance && vol > worst_volume)) {
      worst_distance = dist, worst_volume = vol;
      result.worst_frame = result.frames.size();
    }
    result.frames.push_back(d);
  }
  classes.report(opt, result.differences);
  result.within_tolerance = result.differences.empty();
  return result;
}

std::string format_diff_csv(const DiffResult& r) {
  std::string s = "frame,max_distance,rms_distance,volume_a,volume_b,volume_difference,drift_a,drift_b,drift_difference,"
                  "extent,allowed_distance,problem\n";
  for (const FrameDiff& d : r.frames) {
    s += std::to_string(d.frame);
    for (double x : {d.max_distance, d.rms_distance, d.volume_a, d.volume_b, d.volume_difference, d.drift_a, d.drift_b,
                     d.drift_difference, d.extent, d.allowed_distance}) {
      s += ',';
      append_optional(s, x);
    }
    s += ',' + csv_quoted(d.problem) + '\n';
  }
  return s;
}

void write_diff_csv(const std::string& path, const DiffResult& result) {
  write_file_atomic(path, format_diff_csv(result));
}

}  // namespace volskin
