// The bake: sample every frame of a clip, skin it, correct its volume, measure
// it, hand it to a FrameSink (the output format). Frames are independent;
// workers each own their buffers, so the output is the same bit for bit
// whatever the thread count.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "volskin/bake_options.h"
#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/frame_sink.h"
#include "volskin/report.h"
#include "volskin/skinning.h"

namespace volskin {

struct BakeSummary;

/// What a bake will cost, estimated before anything is written (and printed
/// with the warnings): the sink's bytes, and the wall-clock time from a few
/// frames evaluated first (bake/bake_estimate.h).
struct BakeEstimate {
  uint64_t bytes = 0;         // the files the format writes, the report excluded (FrameSink::estimated_bytes)
  double seconds = 0;         // the whole bake, wall clock, the set-up so far included
  double frame_seconds = 0;   // one frame's evaluation on one thread, as measured
  size_t sampled_frames = 0;  // frames evaluated to measure it
};

struct EvaluatorOptions;  // frame_evaluator.h

/// The frame evaluator's options bake() evaluates its frames with, from
/// `options`: exact_check (oracle, cgal), reference, skinning (its threads
/// from options.threads where 0), correction and close_holes. The one mapping
/// from bake options to evaluator options, and the evaluator's defaults:
/// evaluator_options(BakeOptions{}) equals EvaluatorOptions{}, so that
/// FrameEvaluator(ch) gives a default bake()'s frames. Throws nothing.
EvaluatorOptions evaluator_options(const BakeOptions& options);

struct BakeSummary {
  std::string clip_name;           // clip_label (pose.h): "animation_i" when unnamed; empty when the file has no animation (bind pose)
  size_t frames = 0;               // frames baked
  size_t first_frame = 0;          // grid index of the first frame baked
  size_t measured_frames = 0;      // frames with a defined drift (0: no closed part; the max_abs_* are then 0 but mean nothing)
  double max_abs_skinned_drift = 0;  // over frames, of skinned_drift
  double max_abs_drift = 0;        // over frames, of corrected_drift
  double max_abs_exact_drift = 0;  // over frames, of exact_drift (exact check on)
  double max_abs_lbs_drift = NAN;  // base other than LBS: over frames, of plain LBS's drift (FrameRow::lbs_drift)
  bool drift_defined = false;      // some frame has a drift (a closed part with a target): else the maxima mean nothing
  double seconds = 0;
  size_t parts = 0, closed_parts = 0;  // the character's parts, and those closed (corrected unless the correction is none)
  double closed_vertex_share = 0;      // the share of the vertices in closed parts
  // Time in exact volumes: the per-frame ones (summed over the workers, divided
  // by their number) plus the CGAL check after the frames (wall clock).
  double exact_seconds = 0;
  double cgal_check_seconds = 0;            // of which the CGAL check (wall clock)
  std::vector<size_t> cgal_checked_frames;  // ExactCheck::Fast: the frames CGAL re-checked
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
  BakeEstimate estimate;           // set before the first frame (what on_start sees)
};

/// bake() with options.dry_run: what the bake of `options` would write and
/// take, and its warnings, with nothing written. Throws as bake() (a work or
/// output-size limit is refused alike).
BakeSummary estimate_bake(const Character& ch, BakeOptions options);

/// Called after each finished frame with (frames done, frames in all); from
/// worker threads, one call at a time.
using ProgressFn = std::function<void(size_t, size_t)>;

/// Checks options, work limits and output folder (locked for the whole bake:
/// a second bake into it gets OutputError), then bakes. Glb, Rig and Vat output
/// need the character's input document (load_character keeps it). Throws
/// InputError (bad options or input; OptionError for an option, LimitError
/// beyond a work limit), OutputError (cannot write), Interrupted (cancelled),
/// InternalError (ours: CGAL and the fast exact volume disagree
/// on a checked frame). After a failure the frame files left are a prefix of
/// complete frames (frames 0..k-1); after bad input found in a frame, none.
BakeSummary bake(const Character& ch, const BakeOptions& options, const ProgressFn& progress = {});

/// One finished frame of bake_to_memory: frame.positions (3 per vertex, glTF
/// order) are valid for the duration of the call; frame.normals and
/// frame.bind_deltas are null (a FrameSink of one's own, BakeOptions::make_sink,
/// can ask for them).
using FrameCallback = std::function<void(const FrameView& frame)>;

/// An in-memory bake: bake() with options.in_memory, frames to `on_frame`,
/// the report as the returned summary's rows; no file is read or written but
/// the character's. `on_frame` is called in frame order, one call at a time
/// (from worker threads; frames that finish early wait in a small buffer).
/// options.format and options.make_sink are not used (the sink is
/// `on_frame`'s); output_dir, report_path, component_report_path and frames
/// must be empty (OptionError). Throws as bake(); what `on_frame` throws stops
/// the bake and reaches the caller as it was thrown.
BakeSummary bake_to_memory(const Character& ch, BakeOptions options, const FrameCallback& on_frame,
                           const ProgressFn& progress = {});

}  // namespace volskin
