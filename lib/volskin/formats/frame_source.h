// What `volskin diff` reads of a bake: its frames with geometry, from wherever
// a format keeps them, and one side of a diff (those frames and the report).
// The formats' readers make FrameSources (FormatDescriptor::open_folder,
// open_file); diff/diff_side.h opens the path the user gave.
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
  /// A file the HTML report's viewer loads and plays itself (a rig's .glb);
  /// "": the viewer shows the frames as read.
  virtual std::string viewer_file() const { return ""; }
};

struct Side {
  std::string path;
  std::unique_ptr<FrameSource> geometry;  // null: a report alone
  std::map<size_t, FrameRow> report;      // by frame index
  bool has_report = false;
  std::vector<std::string> problems;  // the folder's report and frames disagree (a difference)
};

}  // namespace volskin
