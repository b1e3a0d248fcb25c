// Where finished frames go. Every output format is a FrameSink: the bake
// evaluates frames on worker threads and hands each to the sink, then calls
// finish() once. A new format is one new sink and its descriptor in the
// format registry (see ARCHITECTURE.md, "Where to add").
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace volskin {

struct Character;
struct Topology;

enum class OutputFormat {
  Obj,   // frame_NNNN.obj, coordinates as shortest round-trip doubles
  Glb,   // frame_NNNN.glb, one static mesh per frame, float32
  Rig,   // <input-stem>.glb: the input rig plus the correction as morph targets
  None,  // report only
  Vat,   // vertex animation textures: positions.exr, normals.exr, mesh.glb, vat.json
  Pc2,   // point cache mesh.pc2 (little-endian, float32) and the mesh it applies to, mesh.obj
  Mdd,   // point cache mesh.mdd (big-endian, float32) and mesh.obj
};

/// The axes and units of the files written (BakeOptions::axes). glTF, and so
/// volskin, is Y-up metres; the report's volumes stay in the input's units.
struct OutputAxes {
  bool z_up = false;  // (x, y, z) -> (x, -z, y), as Blender's glTF importer maps Y-up to Z-up
  double scale = 1;   // every coordinate times this (finite, > 0; 100: centimetres)
  bool identity() const { return !z_up && scale == 1; }
};

/// How the rig output stores its morph targets.
enum class MorphStorage {
  Sparse,    // accessors without bufferView: a sparse block of the non-zero deltas
  Dense,     // every vertex's delta, zeros included (for comparison)
  Smallest,  // per target, whichever of the two takes fewer bytes (a correction
             // that moves most vertices, e.g. CesiumMan's, is smaller dense)
};

/// What a vertex animation texture stores per texel (README, "Vertex animation textures").
enum class VatEncoding {
  Offset,    // RGB = position - rest position (as mesh.glb stores it: float32)
  Absolute,  // RGB = position
};

/// The channel type of an OpenEXR texture. Half (what engines import as
/// "RGBA Half" / RGBA16F): 11 significant bits, largest finite 65504. Float:
/// IEEE binary32.
enum class ExrPrecision { Half, Float };

/// Options of the Vat output.
struct VatOptions {
  VatEncoding encoding = VatEncoding::Offset;
  ExrPrecision precision = ExrPrecision::Half;
  bool normals = true;        // also write normals.exr
  uint32_t max_width = 4096;  // texels a row at most (>= 1)
  bool power_of_two = false;  // pad width and height to powers of two
};

/// What a sink needs from each frame besides its positions.
struct SinkNeeds {
  bool normals = false;            // recomputed vertex normals
  bool quantized_positions = false;  // the file stores less than doubles (float32,
                                     // half): positions are passed through quantize()
                                     // first, so the volumes reported are the file's
  bool bind_deltas = false;        // the correction mapped back to bind space
  bool in_order = false;           // write() holds frames that come early until the ones
                                   // before them came: the bake keeps few frames ahead
};

/// One finished frame. The pointers are valid for the duration of write().
struct FrameView {
  size_t index = 0;                     // k in the clip's frame grid (SinkSpec::first_frame + position in times)
  double time = 0;                      // t_k, seconds
  const double* positions = nullptr;    // 3 per Character vertex, glTF order, as written
  const double* normals = nullptr;      // 3 per vertex, when needs().normals
  const double* bind_deltas = nullptr;  // 3 per vertex, when needs().bind_deltas
};

class FrameSink {
public:
  virtual ~FrameSink() = default;
  virtual SinkNeeds needs() const = 0;
  /// Called from worker threads, frames in any order, different frames at once.
  /// `scratch` belongs to the calling worker (reuse it to avoid allocation).
  virtual void write(const FrameView& frame, std::string& scratch) = 0;
  /// With needs().quantized_positions: replaces each coordinate (3 per
  /// vertex, glTF order) by what a reader of the file gets back. Called from
  /// worker threads.
  virtual void quantize(double* positions) const { (void)positions; }
  /// After every frame was written, from one thread: what needs all frames.
  virtual void finish() {}
  /// After a failure, from one thread once every write() has returned: removes
  /// what write() left for frames `first` and later, so that a partial bake is
  /// a prefix of complete frames (0: nothing of this bake is left).
  virtual void discard_from(size_t first) { (void)first; }
  /// The bytes the sink will write for `frames` frames, estimated before the
  /// bake starts (BakeOptions::max_output_bytes); 0 for nothing.
  virtual uint64_t estimated_bytes(size_t frames) const {
    (void)frames;
    return 0;
  }
  /// The file or folder written, for the summary ("" for none).
  virtual std::string output() const = 0;
  /// Notes from setting the sink up (e.g. an image that could not be embedded),
  /// then those that writing the frames and finish() raised (e.g. a precision
  /// warning), in that order: the setup notes never change.
  virtual std::vector<std::string> warnings() const { return {}; }
};

/// What the built-in sinks need to know.
struct SinkSpec {
  OutputFormat format = OutputFormat::Obj;
  std::string output_dir;        // the bake folder: prepared (and locked) by the first write(), not before
  const Character* character = nullptr;  // must outlive the sink; Glb and Rig need its document
  std::vector<double> times;     // the frame times t_k of the frames baked
  int clip = -1;                 // the baked clip's index, -1 when the file has none
  MorphStorage rig_storage = MorphStorage::Sparse;
  // A frame selection: times[i] is frame first_frame + i of the clip's grid;
  // time_before / time_after are the grid times just outside it (NaN at the
  // clip's ends). Frame files keep their grid index.
  size_t first_frame = 0;
  double time_before = NAN, time_after = NAN;
  bool rig_baked_clip_only = false;  // the rig keeps only the corrected animation
  bool embed_images = false;     // Glb: images in every frame, not files beside them
  VatOptions vat;                // Vat
  const Topology* topology = nullptr;  // Vat: the character's (for mesh.glb's rest normals)
  double fps = 30;               // Vat: the sampling rate, for vat.json
  // The axes of the files. make_frame_sink's sinks write what they are given
  // (the point cache notes the axes in mesh.obj), except the rig (a root node
  // carries them); the bake hands a sink positions, normals and the rest pose
  // already mapped (make_sink_in_axes, formats/registry.h).
  OutputAxes axes;
};

/// The sink for `spec.format`.
std::unique_ptr<FrameSink> make_frame_sink(const SinkSpec& spec);

/// The formats' names ("obj", "glb", ..., "none"), in the order `--format` lists them.
std::vector<std::string> output_format_names();

/// The format named `name` ("obj", ...). Throws OptionError("format") for a name that is none.
OutputFormat output_format(const std::string& name);

/// The name of `f` ("obj", ...).
std::string output_format_name(OutputFormat f);

/// How a bake's summary names the output of `f`: "rig" (one file), "frames in"
/// (a folder of files), "" for none (the report alone).
std::string output_label(OutputFormat f);

/// True when several clips of one input (--animation all) bake into one file
/// of `f` (the rig: ClipsRig, clips_rig.h), false when each clip has its folder.
bool clips_in_one_file(OutputFormat f);

/// Each format with what it writes, for a help text: "obj (frame_NNNN.obj,
/// exact doubles), glb (...), ... or none (report only)".
std::string output_formats_help();

}  // namespace volskin
