// A sampled pose: local transforms of every node, their global matrices, the
// skinning matrix of every joint and the morph weights of every instance.
// Allocated once per worker (make_pose), refilled every frame.
#pragma once

#include <string>
#include <vector>

#include "volskin/character.h"

namespace volskin {

struct Pose {
  std::vector<Vec3> translation;   // per node, local
  std::vector<Quat> rotation;
  std::vector<Vec3> scale;
  std::vector<Mat4> global;        // per node, world
  std::vector<double> joint_matrices;  // 12 per flattened joint: 3x4 column-major, global(joint) * IBM
  std::vector<double> morph_weights;   // per instance, concatenated
  std::vector<size_t> morph_offset;    // per instance: first index into morph_weights
};

/// Buffers sized for `ch`, holding its rest pose.
Pose make_pose(const Character& ch);

/// The clip named `spec`, or numbered `spec` when no clip has that name (an
/// unnamed clip i also as its label, "animation_i"); the first clip when `spec`
/// is empty; nullptr when the file has no animation and `spec` is empty.
/// Throws InputError listing the clips when `spec` matches none.
const Clip* find_clip(const Character& ch, const std::string& spec);

/// How messages name clip i: its name, or for an unnamed clip "animation_i",
/// as `bake --animation all` names its folder. Throws InputError when the
/// character has no clip i.
std::string clip_label(const Character& ch, size_t i);

/// Frame times for a clip: k = 0..K, K = round((end - start) * fps),
/// t_k = min(start + k / fps, end). A single frame at `start` when end == start.
std::vector<double> frame_times(double start, double end, double fps);

/// Rest pose, then every channel of `clip` (may be null) sampled at `time`.
void sample_clip(const Character& ch, const Clip* clip, double time, Pose& pose);

/// Global node matrices and joint skinning matrices from the local transforms.
void evaluate_skeleton(const Character& ch, Pose& pose);

/// Samples one channel at `time` into `out` (channel.width values): the glTF 2.0
/// interpolation rules (slerp for LINEAR rotations, tangents scaled by the key
/// interval for CUBICSPLINE, rotations renormalised).
void sample_channel(const Channel& channel, double time, double* out);

}  // namespace volskin
