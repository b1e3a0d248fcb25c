// Regression diffs of bakes: two output folders (OBJ or glb frames, or a
// vertex animation texture bake, with or without their volume.csv), two
// volume reports, or two single frame files.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace volskin {

struct DiffOptions {
  double tolerance_position = 1e-6;  // largest vertex distance, in scene units
  double tolerance_volume = 1e-6;    // largest relative volume difference
};

struct FrameDiff {
  size_t frame = 0;
  double max_distance = NAN, rms_distance = NAN;  // NaN when no geometry was compared
  double volume_a = NAN, volume_b = NAN;
  double volume_difference = NAN;                 // (V_b - V_a) / |V_a|
  double drift_a = NAN, drift_b = NAN;
  double drift_difference = NAN;                  // drift_b - drift_a
  std::string problem;                            // vertex count or topology differs, ...
};

struct DiffResult {
  std::vector<FrameDiff> frames;
  std::vector<std::string> differences;  // structural: frame counts, vertex counts, topology
  bool within_tolerance = true;
  size_t worst_frame = 0;                // by max_distance, then by |volume_difference|
};

/// Compares `a` and `b`. Throws InputError when either is missing or unreadable
/// (exit code 2 in the CLI); differences are reported in the result.
DiffResult diff_bakes(const std::string& a, const std::string& b, const DiffOptions& options);

/// The per-frame table as CSV.
std::string format_diff_csv(const DiffResult& result);
/// format_diff_csv written to `path` (whole or not at all). Throws OutputError.
void write_diff_csv(const std::string& path, const DiffResult& result);

}  // namespace volskin
