// One side of a diff, as opened from the path the user gave: where its
// positions come from (frame files, a rig replayed, ...: each format's reader,
// formats/frame_source.h) and its report.
#pragma once

#include <string>

#include "formats/frame_source.h"

namespace volskin {

/// Opens a bake folder (frame_NNNN.obj/.glb files or a rig .glb, and/or
/// volume.csv), a report (.csv), a frame file (.obj, static .glb/.gltf) or a
/// rig file (a .glb/.gltf with a skin: replayed). Throws InputError when it is
/// missing, unreadable or malformed (a report with no rows, a frame entry that
/// is not a regular file). Report rows and frames that do not match are listed
/// in Side::problems: the folder is incomplete, which the diff reports as a
/// difference.
Side open_side(const std::string& path);

}  // namespace volskin
