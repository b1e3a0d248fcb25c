// The bake: sample every frame of a clip, skin it, correct its volume, measure
// it, hand it to a FrameSink (the output format). Frames are independent;
// workers each own their buffers, so the output is the same bit for bit
// whatever the thread count.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/frame_sink.h"
#include "volskin/report.h"

namespace volskin {

struct BakeSummary;

struct BakeOptions {
  std::string output_dir;          // required unless format == None and report_path is set
  std::string animation;           // name or index; empty: the first clip
  double fps = 30;
  OutputFormat format = OutputFormat::Obj;
  MorphStorage rig_storage = MorphStorage::Sparse;
  std::string report_path;         // empty: output_dir/volume.csv
  std::string component_report_path;  // empty: none; else one row per frame and closed component
  bool force = false;              // write into a non-empty output_dir
  bool oracle = true;              // CGAL exact volume of every written frame
  unsigned threads = 0;            // 0: one per hardware thread
  CorrectionOptions correction;    // method None: plain skinning, bit for bit
  ReferenceVolume reference = ReferenceVolume::Scaled;
  bool strict = false;             // an open component is an error
  bool close_holes = false;        // cap nearly-closed parts (virtual triangles, never written)
  const std::atomic<bool>* cancel = nullptr;  // set (e.g. from a signal handler) to stop: throws Interrupted
  // Frame selection, in indices of the clip's grid k = 0..K (frame_times):
  // first_frame..last_frame inclusive (a last_frame past K stops at K); and/or
  // by time, the frames with start_time <= t_k <= end_time (NaN: open).
  // Frame files and report rows keep their grid index k and time t_k, and a
  // frame's output depends only on (input, options, k): frames baked in
  // chunks are the same files and rows as one bake (not so the rig, one file
  // holding the frames baked).
  size_t first_frame = 0;
  size_t last_frame = SIZE_MAX;
  double start_time = NAN, end_time = NAN;
  bool rig_baked_clip_only = false;  // rig: keep only the corrected animation (else every animation)
  // Called once, after the set-up and before the first frame, with the
  // summary so far (clip, frames, the rest-time warnings, the verdict): lets a
  // front end print them before a long bake starts.
  std::function<void(const BakeSummary&)> on_start;
};

/// Checks `options` in library terms. Throws OptionError naming the field
/// ("fps", "output_dir", "correction.p/q", ...).
void validate(const BakeOptions& options);

struct BakeSummary {
  std::string clip_name;           // empty when the file has no animation (bind pose)
  size_t frames = 0;               // frames baked
  size_t first_frame = 0;          // grid index of the first frame baked
  size_t measured_frames = 0;      // frames with a defined drift (0: no closed part; the max_abs_* are then 0 but mean nothing)
  double max_abs_skinned_drift = 0;  // over frames, of skinned_drift
  double max_abs_drift = 0;        // over frames, of corrected_drift
  double max_abs_exact_drift = 0;  // over frames, of exact_drift (oracle on)
  double seconds = 0;
  std::string report_path;
  std::string output;              // the sink's output: the frame folder, the rig file, or empty
  std::vector<FrameRow> rows;
  // Grouped: one line per kind, with a count and the largest part. The first
  // early_warnings are known before the first frame (what on_start sees);
  // the rest summarise the frames (parts left uncorrected in some frames, ...).
  std::vector<std::string> warnings;
  size_t early_warnings = 0;
  // Set before the first frame when the correction has nothing to do (every
  // closed part rigidly bound to one joint, or no closed part at all).
  std::string verdict;
};

/// Called after each finished frame with (frames done, frames in all); from
/// worker threads, one call at a time.
using ProgressFn = std::function<void(size_t, size_t)>;

/// Checks options and output folder, then bakes. Glb and Rig output need the
/// character's input document (load_character keeps it). Throws InputError
/// (bad options or input; OptionError for an option), OutputError (cannot
/// write), Interrupted (cancelled).
BakeSummary bake(const Character& ch, const BakeOptions& options, const ProgressFn& progress = {});

}  // namespace volskin
