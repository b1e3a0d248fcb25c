// The HTML report: one self-contained page per bake or per diff, to open from
// the file system (no server, no network). The drift plot is inline SVG (it
// shows without JavaScript); the 3D viewer is three.js (third_party/three,
// MIT), inlined into the page, playing positions embedded as base64 float32.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "volskin/bake.h"
#include "volskin/character.h"
#include "volskin/diff.h"

namespace volskin {

struct BakeReportInput {
  std::string bake_dir;  // the bake folder: volume.csv and its frames, rig or VAT textures
  std::string report_path;  // the bake's report; empty: bake_dir/volume.csv
  // The input character: plain LBS (drift per frame and the viewer's left
  // pane) is computed from it, since a bake folder holds only the corrected
  // shapes. Null: the page has no plain LBS and says why.
  const Character* character = nullptr;
  std::string animation;                        // the clip baked (find_clip's spec; empty: the first)
  ReferenceVolume reference = ReferenceVolume::Scaled;  // the bake's --reference, for plain LBS's drift
  bool close_holes = true;                      // the bake's --close-holes
  const BakeSummary* summary = nullptr;         // bake --html: warnings, timings; null: not known
  std::vector<std::pair<std::string, std::string>> options;  // the bake's options as given (name, value)
  size_t max_viewer_frames = 120;               // frames embedded for the viewer (evenly picked)
};

/// The bake page's HTML. Throws InputError when the folder has no volume.csv
/// or its frames cannot be read (as volskin diff would), naming the file.
std::string bake_report_html(const BakeReportInput& input);

/// bake_report_html written to `path` whole or not at all (OutputError). A
/// page written into the bake folder is written under its lock and listed in
/// its record (bake_folder.h), so that a later bake --force removes it too.
void write_bake_report(const std::string& path, const BakeReportInput& input);

/// The diff page: the verdict, the per-frame distance against the tolerance,
/// the worst frame with A and B overlaid and the per-vertex distance as
/// colour. `a` and `b` are diff_bakes' arguments (their frames are read again
/// for the worst frame).
std::string diff_report_html(const DiffResult& result, const DiffOptions& options, const std::string& a,
                             const std::string& b);

/// diff_report_html written to `path` whole or not at all (OutputError).
void write_diff_report(const std::string& path, const DiffResult& result, const DiffOptions& options,
                       const std::string& a, const std::string& b);

}  // namespace volskin
