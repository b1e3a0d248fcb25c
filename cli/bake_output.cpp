#include "bake_output.h"

#include <cmath>
#include <cstdio>
#include <iterator>
#include <iostream>

namespace cli {
namespace {

// A drift as a percentage, e.g. "4.13 %", "3.9e-13 %".
std::string percent(double drift) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100 * drift);
  return buf;
}

// With a base other than LBS, plain LBS's loss beside the base's: the number
// a user compares against.
std::string skinned_text(const volskin::BakeOptions& o, const volskin::BakeSummary& s) {
  const char* base = o.skinning.method == volskin::SkinningMethod::Dqs   ? "dqs"
                     : o.skinning.method == volskin::SkinningMethod::Cor ? "cor"
                                                                          : nullptr;
  if (!base) return percent(s.max_abs_skinned_drift);
  std::string t = percent(s.max_abs_skinned_drift) + " (" + base;
  if (!std::isnan(s.max_abs_lbs_drift)) t += "; plain LBS " + percent(s.max_abs_lbs_drift);
  return t + ")";
}

std::string drift_text(const volskin::BakeOptions& o, const volskin::BakeSummary& s) {
  if (!s.measured_frames) return "drift undefined (no closed part)";
  const bool correcting = o.correction.method != volskin::CorrectionMethod::None;
  std::string t = "max |drift| ";
  if (correcting) t += "skinned " + skinned_text(o, s) + ", corrected " + percent(s.max_abs_drift);
  else t += skinned_text(o, s) + " (plain skinning)";
  if (o.exact_check != volskin::ExactCheck::Off) {
    t += " (exact: " + percent(s.max_abs_exact_drift);
    if (o.exact_check == volskin::ExactCheck::Cgal) t += ", by CGAL";
    for (size_t i = 0; i < s.cgal_checked_frames.size(); ++i)
      t += (i                                   ? ", "
            : s.cgal_checked_frames.size() == 1 ? "; CGAL agrees on frame "
                                                : "; CGAL agrees on frames ") +
           std::to_string(s.cgal_checked_frames[i]);
    t += ")";
  }
  return t;
}

// The exact check's time, worth saying when it is a noticeable share of the run.
std::string exact_time_text(const volskin::BakeSummary& s) {
  if (!(s.exact_seconds > 0.2 * s.seconds)) return "";
  std::string t = "; the exact check took " + seconds_text(s.exact_seconds) + " of it";
  if (!s.cgal_checked_frames.empty())
    t += " (CGAL's check of " + count_of(s.cgal_checked_frames.size(), "frame") + " " +
         seconds_text(s.cgal_check_seconds) + ")";
  return t;
}

// " of 'Walk' (frames 3-9)": the clip and the frames when a selection was baked.
std::string clip_text(const volskin::BakeOptions& o, const volskin::BakeSummary& s) {
  std::string t = s.clip_name.empty() ? "" : " of '" + s.clip_name + "'";
  const bool subset = o.first_frame || o.last_frame != SIZE_MAX || !std::isnan(o.start_time) || !std::isnan(o.end_time);
  if (subset && s.frames == 1) t += " (frame " + std::to_string(s.first_frame) + ")";
  else if (subset && s.frames)
    t += " (frames " + std::to_string(s.first_frame) + "-" + std::to_string(s.first_frame + s.frames - 1) + ")";
  return t;
}

// "about 37.2 MiB of files and the report, about 2.31 s (from 3 frames evaluated first)".
std::string estimate_text(const volskin::BakeOptions& o, const volskin::BakeSummary& s) {
  const volskin::BakeEstimate& e = s.estimate;
  const std::string files = o.format == volskin::OutputFormat::None ? "the report alone"
                                                                     : "about " + bytes_text(e.bytes) + " of files and the report";
  return files + ", " + (e.seconds < 0.01 ? "" : "about ") + seconds_text(e.seconds) + " (from " +
         count_of(e.sampled_frames, "frame") + " evaluated first)";
}

}  // namespace

std::string count_of(size_t n, const std::string& singular) {
  return std::to_string(n) + " " + singular + (n == 1 ? "" : "s");
}

std::string seconds_text(double seconds) {
  if (seconds < 0.01) return "< 0.01 s";
  char buf[48];
  std::snprintf(buf, sizeof buf, seconds < 100 ? "%.2f s" : "%.0f s", seconds);
  return buf;
}

std::string bytes_text(uint64_t bytes) {
  static const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return count_of(size_t(bytes), "byte");
  double x = double(bytes) / 1024;
  size_t u = 0;
  while (x >= 1024 && u + 1 < std::size(units)) x /= 1024, ++u;
  char buf[48];
  std::snprintf(buf, sizeof buf, x < 10 ? "%.2f %s" : x < 100 ? "%.1f %s" : "%.0f %s", x, units[u]);
  return buf;
}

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

void print_estimate(const volskin::BakeOptions& o, const volskin::BakeSummary& s, const Verbosity& v,
                    const std::string& label) {
  if (!v.summary()) return;
  std::fprintf(stderr, "%sestimate: %s%s, %s\n", label.c_str(), count_of(s.frames, "frame").c_str(),
               clip_text(o, s).c_str(), estimate_text(o, s).c_str());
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
  const std::string output = volskin::output_label(o.format);  // "rig", "frames in" or "" (none)
  std::printf("%sbaked %s%s in %s: %s; report %s%s%s%s; %s\n", label.c_str(), count_of(s.frames, "frame").c_str(),
              clip_text(o, s).c_str(), seconds_text(s.seconds).c_str(), drift_text(o, s).c_str(), s.report_path.c_str(),
              output.empty() ? "" : (", " + output + " ").c_str(), output.empty() ? "" : s.output.c_str(),
              exact_time_text(s).c_str(), parts_text(o, s).c_str());
}

void print_dry_run(const volskin::BakeOptions& o, const volskin::BakeSummary& s, const Verbosity& v,
                   const std::string& label) {
  print_start(s, v);
  if (!v.summary()) return;
  std::printf("%sdry run, nothing written: %s%s, %s; %s into %s\n", label.c_str(), count_of(s.frames, "frame").c_str(),
              clip_text(o, s).c_str(), parts_text(o, s).c_str(), estimate_text(o, s).c_str(),
              o.output_dir.empty() ? o.report_path.c_str() : o.output_dir.c_str());
}

}  // namespace cli
