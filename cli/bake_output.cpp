#include "bake_output.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace cli {
namespace {

// A drift as a percentage, e.g. "4.13 %", "3.9e-13 %".
std::string percent(double drift) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100 * drift);
  return buf;
}

std::string drift_text(const volskin::BakeOptions& o, const volskin::BakeSummary& s) {
  if (!s.measured_frames) return "drift undefined (no closed part)";
  const bool correcting = o.correction.method != volskin::CorrectionMethod::None;
  std::string t = "max |drift| ";
  if (correcting) t += "skinned " + percent(s.max_abs_skinned_drift) + ", corrected " + percent(s.max_abs_drift);
  else t += percent(s.max_abs_skinned_drift) + " (plain skinning)";
  if (o.exact_check != volskin::ExactCheck::Off) {
    t += " (exact: " + percent(s.max_abs_exact_drift);
    if (o.exact_check == volskin::ExactCheck::Cgal) t += ", by CGAL";
    for (size_t i = 0; i < s.cgal_checked_frames.size(); ++i)
      t += (i ? ", " : "; CGAL agrees on frames ") + std::to_string(s.cgal_checked_frames[i]);
    t += ")";
  }
  return t;
}

// The exact check's time, worth saying when it is a noticeable share of the run.
std::string exact_time_text(const volskin::BakeSummary& s) {
  if (!(s.exact_seconds > 0.2 * s.seconds)) return "";
  char num[96];
  std::snprintf(num, sizeof num, "; the exact check took %.2f s of it", s.exact_seconds);
  std::string t = num;
  if (!s.cgal_checked_frames.empty()) {
    std::snprintf(num, sizeof num, " (CGAL's check of %zu frames %.2f s)", s.cgal_checked_frames.size(),
                  s.cgal_check_seconds);
    t += num;
  }
  return t;
}

}  // namespace

Progress::Progress(bool enabled, std::string label) : enabled_(enabled), label_(std::move(label)) {}

void Progress::operator()(size_t done, size_t total) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double secs = std::chrono::duration<double>(now - start_).count();
  const double rate = secs > 0 ? double(done) / secs : 0.0;
  char eta[32] = "";
  if (done != total && rate > 0) std::snprintf(eta, sizeof eta, ", ETA %.0f s", double(total - done) / rate);
  std::fprintf(stderr, "\r  %sframe %zu/%zu (%.0f %%), %.1f frames/s%s   ", label_.c_str(), done, total,
               total ? 100.0 * double(done) / double(total) : 100.0, rate, eta);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

void print_start(const volskin::BakeSummary& s, const Verbosity& v) {
  if (!v.warnings()) return;
  if (!s.verdict.empty()) std::cerr << "note: " << s.verdict << "\n";
  for (size_t i = 0; i < s.early_warnings && i < s.warnings.size(); ++i) std::cerr << "warning: " << s.warnings[i] << "\n";
}

// "2 of 3 parts corrected (98.5 % of the vertices)": how much of the character the correction reached.
std::string parts_text(const volskin::BakeOptions& o, const volskin::BakeSummary& s) {
  const bool correcting = o.correction.method != volskin::CorrectionMethod::None;
  char text[128];
  std::snprintf(text, sizeof text, "%zu of %zu part%s %s (%.1f %% of the vertices)", s.closed_parts, s.parts,
                s.parts == 1 ? "" : "s", correcting ? "corrected" : "closed", 100 * s.closed_vertex_share);
  return text;
}

void print_end(const volskin::BakeOptions& o, const volskin::BakeSummary& s, const Verbosity& v,
               const std::string& label) {
  if (v.warnings())
    for (size_t i = s.early_warnings; i < s.warnings.size(); ++i) std::cerr << "warning: " << s.warnings[i] << "\n";
  if (!v.summary()) return;
  const std::string clip = s.clip_name.empty() ? "" : " of '" + s.clip_name + "'";
  const bool subset = o.first_frame || o.last_frame != SIZE_MAX || !std::isnan(o.start_time) || !std::isnan(o.end_time);
  char range[64] = "";
  if (subset && s.frames) std::snprintf(range, sizeof range, " (frames %zu-%zu)", s.first_frame, s.first_frame + s.frames - 1);
  const bool rig = o.format == volskin::OutputFormat::Rig;
  const bool frames = o.format != volskin::OutputFormat::None;
  std::printf("%sbaked %zu frames%s%s in %.2f s: %s; report %s%s%s%s; %s\n", label.c_str(), s.frames, clip.c_str(),
              range, s.seconds, drift_text(o, s).c_str(), s.report_path.c_str(), rig ? ", rig " : frames ? ", frames in " : "",
              frames ? s.output.c_str() : "", exact_time_text(s).c_str(), parts_text(o, s).c_str());
}

}  // namespace cli
