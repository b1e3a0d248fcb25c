// What `volskin bake` prints: progress (percent and ETA, on a terminal), the
// warnings and verdict before the first frame, the per-frame notes and the
// one-line summary after the last.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "volskin/bake.h"

namespace cli {

/// How much the user asked to see: -q hides progress and the summary, -qq (or
/// --quiet-warnings) the warnings too. Errors are always printed.
struct Verbosity {
  int quiet = 0;
  bool quiet_warnings = false;
  bool progress() const { return quiet == 0; }
  bool summary() const { return quiet == 0; }
  bool warnings() const { return quiet < 2 && !quiet_warnings; }
};

/// "1 frame", "2 frames": `n` and the noun, plural unless n == 1.
std::string count_of(size_t n, const std::string& singular);

/// A duration for a summary: "1.23 s", "< 0.01 s" below 0.01 s (never "0.00 s").
std::string seconds_text(double seconds);

/// A size for a summary: "37.2 MiB", "1.50 GiB", "900 bytes".
std::string bytes_text(uint64_t bytes);

/// Progress on stderr when it is a terminal: "frame 120/300 (40 %), 45 frames/s, ETA 4 s".
class Progress {
public:
  Progress(bool enabled, std::string label);
  void operator()(size_t done, size_t total);

private:
  bool enabled_;
  std::string label_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

/// The verdict and the rest-time warnings (summary.warnings before
/// early_warnings), printed before the first frame.
void print_start(const volskin::BakeSummary& s, const Verbosity& v);

/// The estimate before the first frame, on stderr unless -q: "estimate: 61
/// frames of 'Walk', about 37.2 MiB of files and the report, about 2.31 s (from
/// 3 frames evaluated first)".
void print_estimate(const volskin::BakeOptions& o, const volskin::BakeSummary& s, const Verbosity& v,
                    const std::string& label);

/// `bake --dry-run`: the warnings, then on stdout (unless -q) the frames, the
/// parts corrected, the bytes and the time a bake would take.
void print_dry_run(const volskin::BakeOptions& o, const volskin::BakeSummary& s, const Verbosity& v,
                   const std::string& label);

/// The per-frame notes (the warnings after early_warnings), then the summary
/// line: frames, max |drift| in percent (skinned, corrected, exact and the
/// frames CGAL re-checked; no corrected figure with --correction none;
/// "undefined" without a closed part), seconds, where the output went, and the
/// exact check's time when it is over a fifth of the run. `label` names the input and clip
/// when several are baked ("" for one).
void print_end(const volskin::BakeOptions& o, const volskin::BakeSummary& s, const Verbosity& v,
               const std::string& label);

}  // namespace cli
