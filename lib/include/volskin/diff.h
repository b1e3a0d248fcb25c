// Regression diffs of bakes: two output folders (OBJ or glb frames, a rig, or
// a vertex animation texture bake, with or without their volume.csv), two
// volume reports, two frame files or two rigs. A rig is compared by replaying
// it (volskin's loader, its clip sampled at the baked frame times, skinned
// with its morph targets), so its positions compare with frames or with
// another rig's.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace volskin {

struct DiffOptions {
  double tolerance_position = 1e-6;        // largest vertex distance, in scene units
  double tolerance_position_relative = 0;  // or this fraction of the frame's extent, whichever allows more
  double tolerance_volume = 1e-6;          // largest relative volume difference
};

/// Checks `options`: every tolerance finite and >= 0. Throws OptionError
/// naming it ("tolerance_position", "tolerance_position_relative",
/// "tolerance_volume").
void validate(const DiffOptions& options);

struct FrameDiff {
  size_t frame = 0;                               // A's frame index
  size_t frame_b = 0;                             // B's frame paired with it (the same index when paired by index)
  double time = NAN;                              // A's frame time, when both sides record times
  double max_distance = NAN, rms_distance = NAN;  // NaN when no positions were compared
  double extent = NAN;                            // bounding-box diagonal of A's frame
  double allowed_distance = NAN;                  // the position tolerance for this frame
  double volume_a = NAN, volume_b = NAN;
  double volume_difference = NAN;                 // (V_b - V_a) / |V_a|
  double drift_a = NAN, drift_b = NAN;
  double drift_difference = NAN;                  // drift_b - drift_a
  std::string problem;                            // vertex count or topology differs, ...
};

struct DiffResult {
  std::vector<FrameDiff> frames;         // the frames both sides have, increasing
  // One line per kind of difference ("frames 48-60 only in A (new/)",
  // "positions differ beyond tolerance in frames 3-30 (...)"), none when within tolerance.
  std::vector<std::string> differences;
  bool within_tolerance = true;
  size_t worst_frame = 0;                // index into frames: by max_distance, then by |volume_difference|
  std::string a_kind, b_kind;            // what each side is ("OBJ frames", "rig replayed (...)", "report")
  bool positions_compared = false;       // both sides have geometry
  bool volumes_compared = false;         // some frame has a volume on both sides
  std::string not_compared;              // why positions were not compared, when they were not
  double max_extent = NAN;               // largest extent of A's compared frames
  // Frames are paired by time when both sides record frame times (their
  // reports: a bake folder's volume.csv, or a report): after an fps change
  // only the frames at common times are compared. Otherwise by index.
  bool paired_by_time = false;
  std::string pairing;                   // how, for the summary: "by time, as both sides record frame times", "by index, as B records no frame times"
};

/// Compares `a` and `b`, frame by frame (paired by time or by index, see
/// DiffResult::paired_by_time). Throws InputError when either is missing, unreadable,
/// malformed (an OBJ that does not parse, a non-finite number, a report whose
/// rows do not match its folder's frames) or when they hold nothing to
/// compare (exit code 2 in the CLI); OptionError for bad options.
/// Differences are reported in the result; a NaN never passes.
DiffResult diff_bakes(const std::string& a, const std::string& b, const DiffOptions& options);

/// Opens `path` as diff_bakes would, without comparing: throws InputError
/// where diff_bakes would. For checking a golden bake before a long bake.
void check_diff_input(const std::string& path);

/// The per-frame table as CSV.
std::string format_diff_csv(const DiffResult& result);
/// format_diff_csv written to `path` (whole or not at all). Throws OutputError.
void write_diff_csv(const std::string& path, const DiffResult& result);

}  // namespace volskin
