// The per-frame volume report (CSV), written with full round-trip precision.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "volskin/correction.h"
#include "volskin/topology.h"

namespace volskin {

/// The shape measures of a frame (bake --quality; bake/quality.h defines them).
struct QualityRow {
  double share = NAN, idle = NAN, roughness = NAN, tangential = NAN;
  double inversions = 0, new_inversions = 0, pop = 0, max_displacement_ratio = 0;
  double misplaced = NAN, self_intersections = 0, new_inversions_base = 0;
};

/// What produced a row's exact_volume (the CSV's exact_method column).
enum class ExactMethod : uint8_t {
  None,       // not computed (--oracle off): empty
  Fast,       // "fast": the fast exact volume (FastExactVolume, truncated as CGAL's to_double)
  FastCgal,   // "fast+cgal": the fast exact volume, and CGAL gave the same double
  Cgal,       // "cgal": CGAL's exact volume (Epeck)
};

/// One frame. Volumes are summed over the closed components; drifts are
/// V / V_target - 1. NaN means "not computed" and is written as an empty field.
struct FrameRow {
  size_t frame = 0;
  double time = 0;
  double rest_volume = 0;
  double target_volume = 0;
  double skinned_volume = 0;
  double corrected_volume = 0;
  double skinned_drift = NAN;
  double corrected_drift = NAN;
  double lbs_drift = NAN;  // a base other than LBS: plain LBS's drift of the frame (not in volume.csv)
  double exact_volume = NAN;
  double exact_drift = NAN;
  double max_displacement = 0;
  double rms_displacement = 0;
  ExactMethod exact_method = ExactMethod::None;
  bool has_quality = false;  // the quality columns follow exact_method (bake --quality)
  QualityRow quality;
};

/// One frame of one closed component (Topology::closed_components order).
struct ComponentRow {
  double target = 0, skinned = 0, corrected = 0, exact = NAN;
  double max_displacement = 0, sum_sq_displacement = 0;
  uint32_t vertices = 0;  // glTF vertices of the component
  CorrectionSkip skip = CorrectionSkip::None;
};

/// The header line, without newline.
const char* report_header();
/// The quality columns that follow it with bake --quality.
const char* quality_header();

/// The CSV text for `rows` (header included).
std::string format_report(const std::vector<FrameRow>& rows);

/// The per-component CSV (--report-components): one row per frame and closed
/// component, `rows[k * closed + i]` for the k-th frame, at `times[k]`, whose
/// grid index is first_frame + k.
std::string format_component_report(const std::vector<double>& times, const Topology& topo,
                                    const std::vector<ComponentRow>& rows, size_t first_frame = 0);

/// Parses a report written by format_report (columns found by name; others
/// are allowed and ignored), or by a volskin without the exact_method column
/// (then Cgal where exact_volume is present: only CGAL wrote it then). Throws
/// InputError naming the file and line on an empty file, a header without the
/// columns, a row with another field count, a number that is not finite
/// ("nan", "inf" are never written: an undefined value is an empty field), an
/// empty frame or time, a frame listed twice, or an unknown exact_method. May
/// return no rows (a header alone).
std::vector<FrameRow> read_report(const std::string& path);

}  // namespace volskin
