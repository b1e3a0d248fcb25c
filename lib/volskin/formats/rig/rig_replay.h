// A rig (a rigged glTF, typically volskin's --format rig output) as frames:
// loaded with volskin's loader, its corrected clip sampled at the baked frame
// times and skinned with its morph targets, as a viewer plays it. What the
// diff compares with OBJ/glb frames or another rig.
#pragma once

#include <map>
#include <string>

#include "output/obj_reader.h"
#include "volskin/character.h"

namespace volskin {

class GltfDocument;

class RigReplay {
public:
  /// `doc` has a skin (its path names it in messages). The frames come from the
  /// rig's marker (asset.extras.volskin, rig_marker.h); without one, from
  /// `report_times` (frame -> time, e.g. a volume.csv beside it) on its first
  /// animation; without those, the first animation at 30 fps (frame_times), or
  /// the rest pose as frame 0 when it has none. Throws InputError.
  /// A rig of several corrected clips replays the one recorded with folder
  /// `clip_folder` (its bake's subfolder), the first without one.
  RigReplay(const GltfDocument& doc, const std::map<size_t, double>* report_times, const std::string& clip_folder = "");

  /// Frame index -> time, seconds.
  const std::map<size_t, double>& frames() const { return times_; }
  /// Frame k's skinned positions (glTF vertex order, as the bake writes them)
  /// and the triangles.
  ObjMesh frame(size_t k) const;
  /// How the frames were chosen, for messages ("clip 'Run', 61 frames from the rig's marker").
  const std::string& origin() const { return origin_; }

private:
  Character ch_;
  int clip_ = -1;
  std::map<size_t, double> times_;
  std::string origin_;
};

}  // namespace volskin
