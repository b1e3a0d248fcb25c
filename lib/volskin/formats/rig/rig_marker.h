// What a volskin rig says about itself: which animation carries the
// correction and at which frames, kept in asset.extras.volskin so that a diff
// (or any tool) replays the rig at exactly the baked frame times.
//
//   "asset": {"extras": {"volskin": {"clip": 0, "first_frame": 10, "times": [0.333..., ...]}}}
//
// clip: the corrected animation's index in the rig (-1: the file has none, the
// one frame is the default pose); first_frame: the grid index k of times[0]
// (frame first_frame + i is at times[i]); times: t_k in seconds, as doubles.
// A rig correcting several clips also has "clips": [{clip, first_frame,
// times, folder}, ...], one per corrected clip (the first is the one above;
// folder: the bake's subfolder of that clip, with its volume.csv).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace volskin {

class DocumentEdit;
class GltfDocument;

struct RigMarkerClip {
  int clip = -1;
  size_t first_frame = 0;
  std::vector<double> times;
  std::string folder;  // "" in a one-clip rig
};

struct RigMarker {
  int clip = -1;  // the first corrected clip (a one-clip rig's only one)
  size_t first_frame = 0;
  std::vector<double> times;
  std::vector<RigMarkerClip> clips;  // every corrected clip when there are several, else empty
};

/// Stores `marker` in the edit's asset.extras.volskin. Leaves the document as
/// it is when asset.extras holds something other than an object (returns false).
bool write_rig_marker(DocumentEdit& edit, const RigMarker& marker);

/// Reads the marker back; false when there is none. Throws InputError (naming
/// the document's path and asset.extras.volskin) when there is one that does
/// not make sense.
bool read_rig_marker(const GltfDocument& doc, RigMarker& marker);

}  // namespace volskin
