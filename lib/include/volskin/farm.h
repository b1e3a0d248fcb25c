// Baking on a farm: a plan of tasks (input, clip, frame range, chunk folder),
// one task baked into its own chunk folder, and the merge of the chunks into
// the folder a one-machine bake writes. A frame's output depends only on
// (input, options, frame index), so the merged folder is the same bytes as a
// one-machine bake of the same frames (README, "Farm").
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "volskin/bake.h"

namespace volskin {

class Baker;  // baker.h

/// The frames of a frame spec as farms write them: comma-separated items K,
/// A-B (inclusive) or A-B:S (every S-th frame from A), e.g. "1-3,5,7-20:2".
/// Returns them sorted, each once. Throws OptionError("frames") naming the item.
std::vector<size_t> parse_frame_spec(const std::string& spec);

/// A contiguous run of grid frames, inclusive.
struct FrameRun {
  size_t first = 0, last = 0;
};

/// Sorted, unique `frames` as their maximal contiguous runs.
std::vector<FrameRun> frame_runs(const std::vector<size_t>& frames);

/// "frame_0007"-style name of a chunk folder: "0000-0009" for frames 0..9.
std::string chunk_folder_name(const FrameRun& run);

/// Where the chunks of a bake folder go until they are merged.
constexpr const char* kChunksFolderName = "chunks";

/// A folder name for a clip or file name: letters, digits, '.', '-', '_' kept,
/// anything else '_'; `fallback` for an empty name; unique among `used` (a
/// suffix _2, _3... otherwise), which it joins.
std::string folder_name(const std::string& name, const std::string& fallback, std::set<std::string>& used);

/// The animation spec that finds clip i of `ch` exactly: its name, else its index.
std::string clip_spec(const Character& ch, size_t i);

/// Bakes `options.frames` (set, sorted, unique, not one contiguous run) into
/// options.output_dir: each run as a chunk under OUTPUT/chunks, then merged
/// (merge_chunks), so the folder holds what bakes of the runs one after the
/// other would, with one volume.csv. The summary adds up the runs'. Throws
/// as bake(); after a failure the chunks are removed.
BakeSummary bake_frame_list(const Character& ch, const BakeOptions& options, const ProgressFn& progress = {});

/// Joins the chunks OUTPUT/chunks/<A>-<B>/ of one bake folder into it: the
/// rows of their volume.csv in frame order (the exact_method of the frames a
/// one-machine bake has CGAL re-check: the first, last and worst), their
/// frame files and OBJ materials moved up, then the chunks removed. Throws
/// InputError naming the chunk file and the frame when a frame is in two
/// chunks, and the folder and the frames when a frame of `expected` is in
/// none (or a chunk holds one not expected); nothing is moved then.
void merge_chunks(const std::string& folder, const std::vector<size_t>& expected);

/// One task of a plan: frames first..last of one clip of one input, baked into
/// folder/chunks/<first>-<last>.
struct FarmTask {
  size_t index = 0;
  std::string input;      // the character file, absolute
  std::string animation;  // BakeOptions::animation ("" for the bind pose of a file with no clip)
  size_t first = 0, last = 0;
  std::string folder;     // the (input, clip)'s bake folder, absolute, under `farm`
  std::string farm;       // the plan's folder, absolute
  std::string manifest;   // the plan's file (messages name its line, index + 2)
  uint64_t input_bytes = 0;  // the input's size and content hash when planned
  std::string input_hash;    // "fnv1a64:<16 hex digits>" of its bytes
  std::string chunk() const;  // folder/chunks/<first>-<last>
};

/// "fnv1a64:<16 hex digits>" of the file's bytes, its size in `bytes`. Throws
/// InputError naming the file when it cannot be read.
std::string file_fingerprint(const std::string& path, uint64_t& bytes);

/// Throws InputError naming the input and the manifest's line when task `t`'s
/// input is not the file planned (its size or content hash differ): a bake
/// folder never holds frames of two versions of an input.
void check_task_input(const FarmTask& t);

/// Throws InputError naming the manifest's line when task `t`'s folder, its
/// chunks folder or its chunk resolves (through links) outside the plan's
/// folder, or is a symbolic link: every path a manifest names stays under it.
void check_task_paths(const FarmTask& t);

/// A plan: the bake options (as `volskin bake` arguments, for every task) and the tasks.
struct FarmPlan {
  std::string manifest;                // the file it was read from or written to
  std::vector<std::string> bake_args;
  std::string format;                  // the --format, for information
  std::vector<FarmTask> tasks;
  // The bake options planned (options_to_json in the header, bake_options.h;
  // the callbacks and cancel are not stored): a library reads them back.
  // A manifest written before they were stored has none (has_options false).
  BakeOptions options;
  bool has_options = false;
};

/// The manifest file of a plan in its output folder.
constexpr const char* kManifestFileName = "plan.jsonl";

/// Plans the bake of `inputs` with `options` (clip: options.animation, "all"
/// for every clip; frames: options.frames or the range options select) into
/// output_dir/<input stem>[/<clip>] in tasks of at most `chunk` frames (a task
/// never spans two runs of a frame list). Loads each input. Throws
/// OptionError (chunk 0, a report path, a frame past the clip's end,
/// a frame selection of vat output) and what load_character throws.
FarmPlan plan_farm(const std::vector<std::string>& inputs, const BakeOptions& options, size_t chunk,
                   const std::vector<std::string>& bake_args);

/// Writes `plan` as JSON lines to plan.manifest (atomically): a header line
/// {"volskin_plan":1,"tasks":T,"format":...,"bake_args":[...]}, then one line
/// per task {"task":i,"input":...,"animation":...,"first":A,"last":B,"folder":...}
/// with the folder relative to the manifest's. Throws OutputError, also when
/// the manifest exists, unless `force`: then the earlier plan's chunks and
/// merged bakes in the folders planned are removed first.
void write_manifest(const FarmPlan& plan, bool force);

/// Reads a manifest (a file, or a folder holding plan.jsonl). Throws InputError
/// naming the file and line of what is wrong: also a folder that is absolute,
/// holds a NUL byte, is longer than 1024 characters or resolves outside the
/// manifest's folder, an unknown format, a frame past 1e9.
FarmPlan read_manifest(const std::string& path);

/// Checks a plan's bake options (its header's bake_args parsed) as `plan`
/// checks its own: validate(), no --report or --report-components, the
/// header's format. Throws InputError naming the manifest's line 1; and
/// naming the task's line when its last frame is past options.max_frames.
void check_task_options(const FarmPlan& plan, const FarmTask& t, const BakeOptions& options);

/// True when task `t`'s chunk folder is complete (it only appears whole).
bool task_done(const FarmTask& t);

/// Bakes task `t` with `options` (output, clip and frames replaced by the
/// task's; rig output: the frames' deltas, the rig is made at the merge; vat output: the
/// frames quantized as the VAT sink does, the textures are made at the merge) into a temporary folder beside its chunk, then renames it to the
/// chunk's name, replacing an earlier one: the chunk appears whole or not at
/// all. Throws as bake(); the temporary folder is removed after a failure.
BakeSummary bake_task(const Character& ch, const BakeOptions& options, const FarmTask& t,
                      const ProgressFn& progress = {});
/// bake_task on a Baker built for the task's input with `options`' model
/// options (Baker::run): several tasks of one input share its set-up.
BakeSummary bake_task(const Baker& baker, const BakeOptions& options, const FarmTask& t,
                      const ProgressFn& progress = {});

/// The bake options of a plan's task (its bake_args parsed, as the front end
/// that wrote them parses them). Where none is given, merge_farm takes the
/// options the manifest stores (FarmPlan::options).
using TaskOptionsFn = std::function<BakeOptions(const FarmPlan&, const FarmTask&)>;

/// Merges every bake folder of the plan in `path` (read_manifest): for each,
/// the frames its tasks planned (merge_chunks), holding the folder's lock;
/// for a rig plan then the rig, from the tasks' deltas, for a vat plan the
/// textures, mesh.glb and vat.json, from the tasks' frames, with the options
/// `options` gives (loading the input). A folder already merged (no chunks,
/// a volume.csv, no rig deltas or VAT frames left) is left as it is. Returns the folders
/// merged. Throws as read_manifest, merge_chunks and load_character.
std::vector<std::string> merge_farm(const std::string& path, const TaskOptionsFn& options = {});

}  // namespace volskin
