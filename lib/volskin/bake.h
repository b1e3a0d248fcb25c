// The bake: sample every frame of a clip, skin it, measure it, write it.
// Frames are independent; workers each own their buffers, so the output is the
// same bit for bit whatever the thread count.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "volskin/character.h"
#include "volskin/pose.h"
#include "volskin/report.h"
#include "volskin/topology.h"

namespace volskin {

class ExactVolume;

enum class OutputFormat { Obj, None };

struct BakeOptions {
  std::string output_dir;          // required unless format == None and report_path is set
  std::string animation;           // name or index; empty: the first clip
  double fps = 30;
  OutputFormat format = OutputFormat::Obj;
  std::string report_path;         // empty: output_dir/volume.csv
  bool force = false;              // write into a non-empty output_dir
  bool oracle = true;              // CGAL exact volume of every written frame
  unsigned threads = 0;            // 0: one per hardware thread
};

struct BakeSummary {
  std::string clip_name;           // empty when the file has no animation (bind pose)
  size_t frames = 0;
  double max_abs_drift = 0;        // over frames, of corrected_drift
  double max_abs_exact_drift = 0;  // over frames, of exact_drift (oracle on)
  double seconds = 0;
  std::string report_path;
  std::vector<FrameRow> rows;
  std::vector<std::string> warnings;
};

/// Called after each finished frame with (frames done, frames in all); from
/// worker threads, one call at a time.
using ProgressFn = std::function<void(size_t, size_t)>;

/// Checks options and output folder, then bakes. Throws InputError (bad
/// options or input), OutputError (cannot write).
BakeSummary bake(const Character& ch, const BakeOptions& options, const ProgressFn& progress = {});

/// One frame's worth of work and buffers (allocated once, reused per frame).
class FrameEvaluator {
public:
  FrameEvaluator(const Character& ch, const Topology& topo, bool oracle);
  ~FrameEvaluator();

  /// Poses, skins and measures the frame at `time`; fills `row` (but row.frame).
  void evaluate(const Clip* clip, double time, FrameRow& row);

  /// The frame's output positions (3 per vertex, glTF order) and normals.
  const std::vector<double>& positions() const { return positions_; }
  const std::vector<double>& normals();
  const Pose& pose() const { return pose_; }
  /// Per closed component (topo.closed_components order): target, skinned and exact volumes.
  const std::vector<double>& component_targets() const { return targets_; }
  const std::vector<double>& component_skinned() const { return skinned_; }
  const std::vector<double>& component_exact() const { return exact_; }

private:
  const Character& ch_;
  const Topology& topo_;
  Pose pose_;
  std::vector<double> positions_, welded_, normals_, normal_scratch_, dets_;
  std::vector<double> targets_, skinned_, exact_;
  std::unique_ptr<ExactVolume> oracle_;
  bool normals_valid_ = false;
};

}  // namespace volskin
