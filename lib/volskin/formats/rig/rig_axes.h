// --up / --scale for the rig: its deltas are in bind space, so the axes go on
// a root node above each scene's nodes instead of into the vertices.
#pragma once

#include "volskin/frame_sink.h"

namespace volskin {

class DocumentEdit;

/// With axes other than glTF's, a node "volskin_axes" per scene (rotation +90
/// degrees about X for Z-up: (x, y, z) -> (x, -z, y); scale S) whose children
/// are the scene's root nodes. Throws OutputError when a node is a root of two
/// scenes (it cannot have two parents).
void add_axes_root(DocumentEdit& m, const OutputAxes& axes);

}  // namespace volskin
