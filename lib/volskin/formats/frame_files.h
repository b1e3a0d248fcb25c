// Frame files (frame_NNNN.obj, .glb, a static .gltf) read back, each by its
// format's reader as the registry names it: for diff and a merge's checks.
#pragma once

#include <memory>
#include <string>

#include "formats/frame_source.h"
#include "output/obj_reader.h"

namespace volskin {

/// Reads one baked frame with the reader of the format whose frame file it is
/// (FormatDescriptor::frame_file, frame_file_alias). Refuses, with InputError
/// naming the file: a path that is not a regular file (a folder, FIFO or
/// device is never read), one no format reads, a frame with no vertex, and
/// what the format's reader refuses (a volskin OBJ frame cut short, ...).
ObjMesh read_frame(const std::string& path);

/// The frame files of every format (frame_NNNN.obj/.glb) of the bake folder
/// `dir`, null when it has none (obj's and glb's FormatDescriptor::open_folder).
std::unique_ptr<FrameSource> open_frame_files(const std::string& dir, const Side& side);

/// The one frame file `path` as frame 0 (obj's FormatDescriptor::open_file).
std::unique_ptr<FrameSource> open_frame_file(const std::string& path, const Side& side);

}  // namespace volskin
