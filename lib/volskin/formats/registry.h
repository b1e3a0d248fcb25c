// The output formats, one descriptor each, in one list. What bake, a farm's
// plan, task and merge, diff, the output guard and the CLI know of a format
// is its descriptor: none of them lists the formats by hand. A new format is
// its folder formats/<name>/ (its sink, its readers, descriptor.cpp) and its
// line in formats() (registry.cpp); ARCHITECTURE.md, "Where to add".
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "output/axes_sink.h"
#include "volskin/frame_sink.h"

namespace volskin {

struct BakeOptions;
struct Character;
class FrameSource;
struct ObjMesh;
struct RigClipFolder;
struct Side;

/// The frames a format's bake may select.
enum class FrameRule {
  Any,        // a range or a list of frames (one file per frame)
  OneRange,   // a range, not a list with gaps (one file holds consecutive frames)
  WholeClip,  // the clip's every frame, no selection
};

struct FormatDescriptor {
  const char* name = "";  // --format's value and a plan's "format" ("obj", ...)
  OutputFormat format = OutputFormat::None;
  const char* help = "";  // what it writes, for --format's help
  FrameRule frames = FrameRule::Any;
  const char* frames_refusal = "";  // the OptionError("frames") for a selection `frames` refuses
  bool needs_document = false;      // its sink reads the input document (load_character)
  bool own_axes = false;            // its sink applies OutputAxes itself (make_sink_in_axes leaves it alone)
  const char* farm_refusal = nullptr;  // null: a plan may bake it; else why a plan refuses it
  /// Its frame files, frame_NNNN<frame_file> (".obj"), one per frame; null: it writes none.
  const char* frame_file = nullptr;
  const char* frame_file_alias = nullptr;  // another extension read as one of its frames (".gltf")
  const char* frame_label = "";            // diff's name for such files: "OBJ" ("OBJ frames")
  /// Reads one of its frame files: positions and triangles (diff, a merge's
  /// checks). Throws InputError.
  ObjMesh (*read_frame)(const std::string& path) = nullptr;
  /// diff: one file of it given alone (a frame, or a rig replayed).
  std::unique_ptr<FrameSource> (*open_file)(const std::string& path, const Side& side) = nullptr;
  /// A farm task's part files, frame_NNNN<part_file> (".rigdelta": raw doubles); null: none.
  const char* part_file = nullptr;
  const char* output_label = "frames in";  // the bake's summary line: ", frames in DIR"; "": no output
  bool clips_in_one_file = false;          // several clips (--animation all) bake into one file of it
  /// Its sink (make_frame_sink).
  std::unique_ptr<FrameSink> (*make_sink)(const SinkSpec& spec) = nullptr;
  /// A farm task's sink, when a task writes parts the merge assembles (null:
  /// make_sink's files, which the merge moves up).
  std::unique_ptr<FrameSink> (*make_part_sink)(const SinkSpec& spec) = nullptr;
  /// The merge, for a format with parts: true when `folder` holds parts not yet assembled.
  bool (*has_parts)(const std::string& folder) = nullptr;
  /// The merge, before the chunks' files are moved up (null: nothing).
  void (*gather_parts)(const std::string& folder) = nullptr;
  /// The merge: the bake folder `folder` of frames first..last from its parts, as one machine writes it.
  void (*assemble)(const std::string& folder, const Character& ch, const BakeOptions& o, size_t first,
                   size_t last) = nullptr;
  /// The merge, when an input's several clip folders make one file (the rig
  /// of several clips); null: each folder is assembled alone.
  void (*assemble_clips)(const std::vector<RigClipFolder>& clips, const Character& ch) = nullptr;
  /// Would its bake of `ch` write a file named `name` into the bake folder
  /// (besides the report and the folder's record)? (the output guard)
  bool (*writes_file)(const std::string& name, const Character& ch) = nullptr;
  /// diff: the frames of the bake folder `dir`, null when it holds none of
  /// this format. Formats sharing a reader share the function (tried once).
  std::unique_ptr<FrameSource> (*open_folder)(const std::string& dir, const Side& side) = nullptr;
  int open_order = 0;  // diff tries the readers lowest first: the most particular folder first
  /// validate(): the format's own options (throws OptionError); null: none.
  void (*check_options)(const BakeOptions& o) = nullptr;
};

/// Every format, in the order --format lists them ("none" last).
const std::vector<const FormatDescriptor*>& formats();

/// The format named `name`, null for none.
const FormatDescriptor* find_format(const std::string& name);

/// The descriptor of `f`.
const FormatDescriptor& format_of(OutputFormat f);

/// The format one of whose frame files `path` is (by its extension or
/// alias), null for none.
const FormatDescriptor* frame_file_format(const std::string& path);

/// The extensions of every format's frame files (".obj", ".glb"), in
/// formats()'s order; with `parts` also the farm's part files (".rigdelta").
std::vector<std::string> frame_file_extensions(bool parts);

/// The sink of `spec` (`make(spec)`, make_frame_sink when `make` is empty),
/// receiving its frames in spec.axes (make_axes_sink) unless the axes are
/// glTF's, the format applies them itself (`own_axes`: the rig's root node) or
/// it is the report alone.
std::unique_ptr<FrameSink> make_sink_in_axes(const SinkSpec& spec, const SinkMaker& make);

/// The names of the formats for which `pred` holds, as a sentence lists them
/// ("obj, glb, rig, vat or none" for `word` "or").
std::string format_names(bool (*pred)(const FormatDescriptor&), const char* word);

}  // namespace volskin
