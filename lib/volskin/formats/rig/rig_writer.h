// The rig output: the input glTF as it was -- skeleton, skins, every
// animation, materials, textures -- plus the volume correction as morph
// targets, one self-contained .glb that any glTF viewer plays corrected.
//
// glTF applies morph targets before skinning, in bind space, so frame k's
// correction is stored as bind-space deltas d_i (bind_space_delta() of the
// world displacements u_i: skinning bind + d_i moves vertex i by u_i). Each
// skinned mesh node gets one morph target per sampled frame that moves it
// (see Sizes), after its own targets, and a LINEAR `weights` channel in each baked clip with keys at the
// frame times t_k: target k has weight 1 at t_k and crossfades linearly into
// target k+1 by t_k+1. Between samples a viewer so shows the skinned pose of
// that instant with the blend (1-a) d_k + a d_k+1 -- not the correction that
// instant would get, but continuous and exact at every t_k.
//
// What changes in the file besides the new targets:
// - every buffer is merged into the one BIN chunk and every image is embedded
//   (an image that cannot be read keeps its uri, see warnings());
// - a mesh used by another node as well is copied, one per skinned node, as
//   corrections differ per node (e.g. one mesh skinned twice);
// - an existing weights channel of a node in the baked clip is merged into
//   the new one: resampled at the union of its keys and the t_k. LINEAR keeps
//   its values exactly; STEP becomes LINEAR with an extra key one float32 ulp
//   before each of its keys, a ramp one ulp long; CUBICSPLINE becomes LINEAR
//   through its values at its keys and at the t_k, an approximation between;
// - weights channels of that node in other animations are widened with
//   zeros for the new targets (those animations play uncorrected), and
//   mesh.weights / node.weights defaults get zeros appended;
// - mesh.extras.targetNames, where the names can be kept consistent, gets
//   "volskin_<k>" for the new targets;
// - WEIGHTS_n that the Khronos validator finds not normalised (float32 sum of
//   a vertex's weights off 1 by more than 2e-7 per weight) are written again,
//   normalised as volskin skins with them (rig_skin_weights.cpp);
// - asset.generator names volskin.
// With no animation (clip -1) a single frame is stored with node.weights
// giving it weight 1; several frames get a new animation "volskin".
// asset.extras.volskin records the corrected animation and the frame times
// (rig_marker.h), so that `volskin diff` replays the rig at exactly those.
//
// Sizes: a node gets a target per frame whose correction moves one of its
// vertices (frames with the same float32 deltas share one); the sparse targets
// cost 13-16 bytes per non-zero delta (index and value; a 1-element block for
// a primitive of the node that the frame does not move), the weights channels
// 4 * keys * targets bytes per node and corrected clip (keys about K + 1:
// quadratic in K, and with several clips each clip's channel spans every
// clip's targets).
#pragma once

#include <cstddef>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/rig/rig_edit.h"
#include "volskin/character.h"
#include "volskin/frame_sink.h"

namespace volskin {

/// Which frames of the clip's grid the rig holds, and what else it keeps.
struct RigFrameSpan {
  size_t first_frame = 0;                  // grid index k of times[0]
  double time_before = NAN, time_after = NAN;  // grid times just outside a frame selection (NaN: none)
  bool baked_clip_only = false;            // drop the other animations (--rig-clips baked)
  OutputAxes axes;                         // --up/--scale: a root node above the scenes (rig_axes.h)
};

/// One corrected clip of a rig: which animation, at which frames.
struct RigClipFrames {
  int clip = -1;              // the animation's index in the input, -1 when the file has none
  std::vector<double> times;  // t_0 < ... < t_K (frame_times(), or a selection of them)
  RigFrameSpan span;          // its selection (baked_clip_only: the first clip's counts)
  std::string folder;         // the bake's subfolder of the clip (in the marker; "" for one clip)
};

class RigWriter {
public:
  /// `ch` must carry its input document (load_character); both must outlive
  /// the writer. `clip`: the baked animation's index in the input's
  /// animations, -1 when the file has none.
  /// `times`: the frame times t_0 < ... < t_K (frame_times()); frame k becomes
  /// morph target k. Reads the images to embed. Throws InputError when two
  /// frame times round to the same float32 (key times are float32).
  /// `span`: a frame selection (targets for those frames only; outside them
  /// the weights fade to 0 by span.time_before / time_after, so the clip
  /// plays uncorrected there) and whether other animations are kept.
  RigWriter(const Character& ch, int clip, std::vector<double> times, RigFrameSpan span = {});
  /// A rig correcting several clips, each with its own weights channels
  /// (the targets of the other clips at weight 0 in it). Distinct animations
  /// of the input, none -1 when there are several.
  RigWriter(const Character& ch, std::vector<RigClipFrames> clips);
  /// A rig whose clips are added one by one (add_clip), e.g. as each is baked.
  explicit RigWriter(const Character& ch);
  /// Adds a corrected clip (checked as the constructor checks them); returns
  /// its index c for set_frame. Not concurrently with set_frame.
  size_t add_clip(RigClipFrames clip);

  /// Frame k's bind-space deltas (of clip 0, or of clips[c]): 3 doubles per
  /// Character vertex, Character order. Stored as float32; only vertices with
  /// a non-zero float32 delta are kept. Different k may be set from different
  /// threads at once (each k has its own slot); the same k must not be. A
  /// frame never set has no correction.
  void set_frame(size_t k, const double* deltas) { set_frame(0, k, deltas); }
  void set_frame(size_t c, size_t k, const double* deltas);

  /// The .glb. Not concurrently with set_frame; may be called more than once
  /// (e.g. Sparse and Dense to compare sizes). A node gets one morph target
  /// per distinct non-zero float32 correction of its vertices (frames with the
  /// same deltas share one, a frame without any has none); a rig with nothing
  /// to correct is the input with no new targets or weights channels.
  std::string finish(MorphStorage storage = MorphStorage::Sparse) const;

  /// Frames of all clips.
  size_t frame_count() const { return frames_.size(); }
  /// Vertices with a non-zero delta, summed over the frames.
  size_t nonzero_deltas() const;
  /// Images that could not be embedded. Filled by the constructor.
  const std::vector<std::string>& warnings() const { return warnings_; }

private:
  void add_morph_targets(MorphStorage storage, const std::vector<InstanceTargets>& targets, RigEdit& e) const;
  void extend_defaults(const std::vector<InstanceTargets>& targets, RigEdit& e) const;
  void write_marker(RigEdit& e) const;
  void read_images();

  const GltfDocument& input_;
  const Character& ch_;
  std::string input_path_;
  std::vector<RigClipFrames> clips_;
  std::vector<std::vector<float>> key_times_;  // per clip: float32(times)
  std::vector<size_t> first_;                  // per clip: its frame 0 in frames_
  std::vector<RigFrameDeltas> frames_;
  std::vector<EmbeddedImage> images_;  // per input image; only those not in a bufferView are filled
  std::vector<std::string> warnings_;
};

/// Throws InputError naming `source`, the frame and the vertex when a
/// bind-space delta (3 per vertex) does not fit the rig's float32.
void check_rig_deltas(const std::string& source, size_t frame, const double* deltas, uint32_t vertices);

/// Only the baked animations carry the correction, and a viewer plays the
/// first one unless told otherwise: a note saying so when the rig keeps
/// animations it does not correct (`clips` baked, of `ch`'s clips), else "".
std::string rig_clips_note(const Character& ch, int clip, bool baked_clip_only);
std::string rig_clips_note(const Character& ch, const std::vector<int>& clips, bool baked_clip_only);

}  // namespace volskin
