// `volskin diff` on a point-cache bake folder (--format pc2 / mdd): its
// frames are the cache's, on mesh.obj's triangles.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "formats/frame_source.h"

namespace volskin {

/// The cache of `dir` (mesh.pc2 or mesh.mdd, with mesh.obj) as frames, null
/// when the folder has neither. Frame indices: PC2's start frame on; MDD's
/// from `report` (volume.csv's frames, in order) when it has one row per
/// cache frame, else 0 on. Throws InputError when the cache or mesh.obj is
/// malformed or they disagree on the vertex count, or both caches are there.
std::unique_ptr<FrameSource> open_point_cache(const std::string& dir, const std::map<size_t, FrameRow>& report);

}  // namespace volskin
