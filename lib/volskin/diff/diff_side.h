// One side of a diff, as opened from the path the user gave: where its
// positions come from (frame files, a rig replayed, ...) and its report.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "output/obj_reader.h"
#include "volskin/report.h"

namespace volskin {

/// Frames with geometry: read from files, or computed (a rig replayed). A new
/// kind of bake output the diff should read is one more FrameSource, made by
/// its format's FormatDescriptor::open_folder (formats/registry.h).
class FrameSource {
public:
  virtual ~FrameSource() = default;
  /// The frame indices it has, increasing.
  virtual std::vector<size_t> frames() const = 0;
  /// Frame k's positions (3 per vertex, glTF order) and triangles. Throws InputError.
  virtual ObjMesh read(size_t k) const = 0;
  /// What it is, for the summary ("OBJ frames", "rig replayed at ...").
  virtual std::string describe() const = 0;
};

struct Side {
  std::string path;
  std::unique_ptr<FrameSource> geometry;  // null: a report alone
  std::map<size_t, FrameRow> report;      // by frame index
  bool has_report = false;
  std::vector<std::string> problems;      // the folder's report and frames disagree (a difference)
};

/// The rig candidates of a bake folder: its .glb/.gltf files other than
/// frame files and hidden ones, sorted (one: the rig).
std::vector<std::string> rig_files(const std::string& dir);

/// The frame files (frame_NNNN.obj/.glb) of the bake folder `dir`, null
/// when it has none (obj's and glb's FormatDescriptor::open_folder).
std::unique_ptr<FrameSource> open_frame_files(const std::string& dir, const Side& side);

/// The rig of the bake folder `dir`, replayed; null when it has no rig
/// candidate, InputError when it has several (rig's open_folder).
std::unique_ptr<FrameSource> open_rig_folder(const std::string& dir, const Side& side);

/// Opens a bake folder (frame_NNNN.obj/.glb files or a rig .glb, and/or
/// volume.csv), a report (.csv), a frame file (.obj, static .glb/.gltf) or a
/// rig file (a .glb/.gltf with a skin: replayed). Throws InputError when it is
/// missing, unreadable or malformed (a report with no rows, a frame entry that
/// is not a regular file). Report rows and frames that do not match are listed
/// in Side::problems: the folder is incomplete, which the diff reports as a
/// difference.
Side open_side(const std::string& path);

}  // namespace volskin
