#include "formats/rig/rig_replay.h"

#include "formats/rig/rig_marker.h"
#include "gltf/document.h"
#include "gltf/reader.h"
#include "rig/skinning.h"
#include "volskin/errors.h"
#include "volskin/pose.h"

namespace volskin {

RigReplay::RigReplay(const GltfDocument& doc, const std::map<size_t, double>* report_times,
                     const std::string& clip_folder)
    : ch_(character_from_document(doc)) {
  const std::string& path = doc.path;
  RigMarker marker;
  if (read_rig_marker(doc, marker)) {
    RigMarkerClip chosen{marker.clip, marker.first_frame, marker.times, ""};
    for (const RigMarkerClip& c : marker.clips)
      if (!clip_folder.empty() && c.folder == clip_folder) chosen = c;
    if (!clip_folder.empty() && chosen.folder != clip_folder)
      throw InputError(path, "asset.extras.volskin.clips", "records no clip baked into folder '" + clip_folder + "'");
    clip_ = chosen.clip;
    for (size_t i = 0; i < chosen.times.size(); ++i) times_[chosen.first_frame + i] = chosen.times[i];
    origin_ = std::to_string(times_.size()) + " frame times recorded in the rig";
    if (marker.clips.size() > 1 && clip_folder.empty())
      origin_ += " (the first of its " + std::to_string(marker.clips.size()) + " corrected clips; diff a clip's folder for another)";
  } else if (report_times && !report_times->empty()) {
    clip_ = ch_.clips.empty() ? -1 : 0;
    times_ = *report_times;
    origin_ = "the frame times of the volume.csv beside it (the rig records none)";
  } else if (!ch_.clips.empty()) {
    clip_ = 0;
    const std::vector<double> t = frame_times(ch_.clips[0].start, ch_.clips[0].end, 30);
    for (size_t k = 0; k < t.size(); ++k) times_[k] = t[k];
    origin_ = "30 fps (the rig records no frame times)";
  } else {
    times_[0] = 0;
    origin_ = "rest pose (no animation)";
  }
  if (clip_ >= 0)
    origin_ = (ch_.clips[size_t(clip_)].name.empty() ? "animation " + std::to_string(clip_)
                                                      : "'" + ch_.clips[size_t(clip_)].name + "'") +
              " at " + origin_;
}

ObjMesh RigReplay::frame(size_t k) const {
  const auto it = times_.find(k);
  if (it == times_.end()) throw InternalError("RigReplay::frame: no frame " + std::to_string(k));
  Pose pose = make_pose(ch_);
  sample_clip(ch_, clip_ >= 0 ? &ch_.clips[size_t(clip_)] : nullptr, it->second, pose);
  evaluate_skeleton(ch_, pose);
  ObjMesh m;
  m.positions.resize(size_t(ch_.vertex_count()) * 3);
  skin_positions(ch_, pose, m.positions.data());
  m.triangles = ch_.triangles;
  return m;
}

}  // namespace volskin
