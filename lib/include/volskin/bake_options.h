// A bake's options, by concern: how frames are computed (ModelOptions, fixed
// when a Baker is built), which frames (FrameSelection), what is written and
// where (OutputOptions), and how much work a bake may ask for (WorkLimits).
// BakeOptions is all four, for the one-off bake() and for the CLI; each part
// is written to and read from JSON (options_to_json, options_from_json), as a
// farm plan stores them.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "volskin/correction.h"
#include "volskin/frame_sink.h"
#include "volskin/skinning.h"

namespace volskin {

struct BakeSummary;  // bake.h

/// How the exact volume of the written frames (the report's exact_volume) is
/// computed and checked.
enum class ExactCheck {
  Fast,  // the fast exact volume on every frame, and CGAL on the first, the last and the
         // worst (largest |exact_drift|) frames, which must give the same doubles
  Cgal,  // CGAL's exact volume on every frame (the oracle itself; about 1,000x slower)
  Off,   // none: exact_volume and exact_drift are empty
};

/// How each frame is computed and measured: what a Baker builds once.
struct ModelOptions {
  SkinningOptions skinning;      // the base skinning under the correction (LBS: glTF's own)
  CorrectionOptions correction;  // method None: plain skinning, bit for bit
  ReferenceVolume reference = ReferenceVolume::Scaled;
  bool strict = false;      // an open component is an error
  bool close_holes = true;  // cap nearly-closed parts (virtual triangles, never written) so they are corrected
  ExactCheck exact_check = ExactCheck::Fast;  // exact volume of every written frame
  bool quality = false;                       // shape measures per frame as extra report columns (bake/quality.h);
                                              // evaluates the previous frame again for the pop measure
  unsigned threads = 0;                       // 0: one per hardware thread
};

/// Which frames: a clip sampled at fps, and a part of its grid.
struct FrameSelection {
  std::string animation;  // name or index; empty: the first clip
  double fps = 30;
  // In indices of the clip's grid k = 0..K (frame_times): first_frame..last_frame
  // inclusive (a last_frame past K stops at K); and/or by time, the frames
  // with start_time <= t_k <= end_time (NaN: open). Frame files and report
  // rows keep their grid index k and time t_k, and a frame's output depends
  // only on (input, options, k): frames baked in chunks are the same files and
  // rows as one bake (not so the rig, one file holding the frames baked).
  size_t first_frame = 0;
  size_t last_frame = SIZE_MAX;
  double start_time = NAN, end_time = NAN;
  // Or a list of grid frames (sorted, unique; a farm's "1-3,5,7-20:2",
  // parse_frame_spec in farm.h) instead of the above: its contiguous runs are
  // baked one after the other and merged (farm.h, bake_frame_list).
  std::vector<size_t> frames;
};

/// What is written, and where.
struct OutputOptions {
  std::string output_dir;  // required unless format == None and report_path is set
  OutputFormat format = OutputFormat::Obj;
  MorphStorage rig_storage = MorphStorage::Sparse;
  VatOptions vat;                     // format Vat: encoding, precision, normals, layout
  OutputAxes axes;                    // the files' up axis and scale (every format; the report stays in input units)
  std::string report_path;            // empty: output_dir/volume.csv
  std::string component_report_path;  // empty: none; else one row per frame and closed component
  // Write no file: no output_dir, no report_path (the report is
  // BakeSummary::rows, format_report() gives volume.csv's text); the frames go
  // to make_sink's sink, or nowhere with format None (bake_to_memory).
  bool in_memory = false;
  bool force = false;                // write into a non-empty output_dir
  bool rig_baked_clip_only = false;  // rig: keep only the corrected animation (else every animation)
  bool embed_images =
      false;  // glb: each frame embeds the images (else one shared copy, texture_<i>.<ext>, beside them)
  // The sink for the frames instead of the format's own (make_frame_sink); the
  // farm's rig tasks write per-frame deltas through it (farm.h). Not in JSON.
  std::function<std::unique_ptr<FrameSink>(const SinkSpec&)> make_sink;
  // Called once, after the set-up and before the first frame, with the
  // summary so far (clip, frames, the rest-time warnings, the verdict): lets a
  // front end print them before a long bake starts. Not in JSON.
  std::function<void(const BakeSummary&)> on_start;
  // Set up, check the limits and estimate the cost, then return the summary
  // so far (frames, parts, warnings, estimate; no rows) before anything is
  // written: no folder is made, no report, on_start is not called.
  bool dry_run = false;
  // Set (e.g. from a signal handler) to stop the run: throws Interrupted. Not in JSON.
  const std::atomic<bool>* cancel = nullptr;
};

/// Work limits, checked before the output folder is touched (LimitError).
/// Beyond a real character -- a 1M-vertex, 1,000-frame bake is 1e9
/// vertex-frames and ~200 GB of OBJ -- they stop a small file from asking for
/// hours, gigabytes of memory or terabytes of output. The output must also fit
/// the free space of its filesystem (OutputError).
struct WorkLimits {
  size_t max_frames = 30000;                       // frames sampled: 16'40" at 30 fps (at most 1e9)
  uint64_t max_vertex_frames = uint64_t(1) << 32;  // vertices x frames
  // The sink's estimate of the bytes it writes: 16 GiB, well above a real
  // character's bake at the defaults (docs/CLI.md, "Work limits"), below a mistaken
  // --fps 200 of a long clip.
  uint64_t max_output_bytes = uint64_t(16) << 30;
  // Vertices skinned in all (LoadLimits::max_vertices: checked from the
  // file's counts when it is loaded, and again here): a mesh shared by several
  // skinned nodes is skinned (and written, and measured) once per node.
  uint64_t max_vertices = uint64_t(1) << 24;
  // Vertices skinned per vertex the file holds, once they are more than
  // kInstancingFloor (gltf.h) in all: a small character may instance a small
  // mesh 84 times; a 140 KB file instancing one 513 times asks for 551k vertices.
  uint32_t max_instancing = 16;
};

/// Everything a bake takes: the four concerns in one (their fields by name,
/// o.fps, o.correction, ...; or a part, static_cast<FrameSelection&>(o)).
struct BakeOptions : ModelOptions, FrameSelection, OutputOptions, WorkLimits {};

/// Checks one concern in library terms. Throws OptionError naming the field
/// ("correction.p/q", "fps", "output_dir", "vat.max_width", "max_frames", ...).
void validate(const ModelOptions& model);
void validate(const WorkLimits& limits);
/// The selection and the output of `options` (their checks need each other:
/// a whole-clip format takes no frame range).
void validate_run(const BakeOptions& options);
/// All of it, in the order: fps, model, output, limits, frames.
void validate(const BakeOptions& options);

/// `options` as a JSON object, one member per concern ("model", "selection",
/// "output", "limits"), every field by the name it has here, enums by their
/// CLI names ("lbs", "smooth", "obj", ...). The callbacks (make_sink,
/// on_start) and cancel are not written. Throws nothing.
std::string options_to_json(const BakeOptions& options);

/// Reads options_to_json's text: members left out keep their defaults; an
/// unknown member, a wrong type or an unknown name throws InputError naming
/// `source` (the file it came from) and the member ("model.correction.p").
/// The result is not validated (validate() does it).
BakeOptions options_from_json(const std::string& text, const std::string& source);

}  // namespace volskin
