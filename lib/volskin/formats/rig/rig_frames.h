// A rig read back for diff: its clip replayed frame by frame (rig_replay), and
// which .glb of a bake folder is the rig.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "formats/frame_source.h"

namespace volskin {

/// The rig candidates of a bake folder: its .glb/.gltf files other than
/// frame files and hidden ones, sorted (one: the rig).
std::vector<std::string> rig_files(const std::string& dir);

/// The .glb/.gltf `path`: with a skin, a rig replayed at the report's times of
/// `side` (its clip baked into folder `clip_folder` when given), otherwise a
/// static frame (glb's FormatDescriptor::open_file). Throws InputError.
std::unique_ptr<FrameSource> open_gltf_frames(const std::string& path, const Side& side,
                                              const std::string& clip_folder = "");

/// glb's FormatDescriptor::open_file: open_gltf_frames without a clip folder.
std::unique_ptr<FrameSource> open_gltf_file(const std::string& path, const Side& side);

/// The rig of the bake folder `dir`, replayed; null when it has no rig
/// candidate, InputError when it has several (rig's open_folder).
std::unique_ptr<FrameSource> open_rig_folder(const std::string& dir, const Side& side);

}  // namespace volskin
