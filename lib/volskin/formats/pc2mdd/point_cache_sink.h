// The sinks of `--format pc2` and `--format mdd`: one point cache for the
// whole character (every skinned node and primitive, in glTF order) and the
// mesh it applies to. One cache, not one per node: a frame is then the same
// vertex array as the OBJ frames and the report, one file pair to hand over,
// one Mesh Cache modifier in Blender. The README's "Point caches" section is
// the reference.
#pragma once

#include <memory>

#include "volskin/frame_sink.h"

namespace volskin {

/// The files of a point-cache bake.
constexpr const char* kPointCacheMeshFileName = "mesh.obj";
constexpr const char* kPc2FileName = "mesh.pc2";
constexpr const char* kMddFileName = "mesh.mdd";

/// For spec.format Pc2 or Mdd. Frames are float32 (needs().quantized_positions:
/// the report measures what the cache holds); write() puts each frame at its
/// place in a temporary file from any thread, finish() writes mesh.obj (and
/// its materials.mtl and textures) and then renames the cache into place, so
/// that a folder with mesh.pc2/mesh.mdd is complete; an unfinished bake leaves
/// no cache. Throws InputError when the character has no triangles.
std::unique_ptr<FrameSink> make_point_cache_sink(const SinkSpec& spec);

}  // namespace volskin
