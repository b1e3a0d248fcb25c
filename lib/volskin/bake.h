// The bake: sample every frame of a clip, skin it, correct its volume, measure
// it, write it. Frames are independent; workers each own their buffers, so the
// output is the same bit for bit whatever the thread count.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/pose.h"
#include "volskin/report.h"
#include "volskin/rig_writer.h"
#include "volskin/topology.h"

namespace tinygltf {
class Model;
}

namespace volskin {

class ExactVolume;

enum class OutputFormat {
  Obj,   // frame_NNNN.obj, coordinates as shortest round-trip doubles
  Glb,   // frame_NNNN.glb, one static mesh per frame, float32
  Rig,   // <input-stem>.glb: the input rig plus the correction as morph targets
  None,  // report only
};

/// The volume each closed component is held to.
enum class ReferenceVolume {
  Scaled,      // bind volume (the mesh as stored) scaled by the joints' determinants
  Morphed,     // the same from the bind mesh with the frame's morph weights applied
  Bind,        // the bind volume, whatever the joints do
  FirstFrame,  // the skinned volume of frame 0
};

struct BakeOptions {
  std::string output_dir;          // required unless format == None and report_path is set
  std::string animation;           // name or index; empty: the first clip
  double fps = 30;
  OutputFormat format = OutputFormat::Obj;
  std::string report_path;         // empty: output_dir/volume.csv
  std::string component_report_path;  // empty: none; else one row per frame and closed component
  bool force = false;              // write into a non-empty output_dir
  bool oracle = true;              // CGAL exact volume of every written frame
  unsigned threads = 0;            // 0: one per hardware thread
  CorrectionOptions correction;    // method None: plain skinning, bit for bit
  ReferenceVolume reference = ReferenceVolume::Scaled;
  bool strict = false;             // an open component is an error
  bool close_holes = false;        // cap nearly-closed parts (virtual triangles, never written)
  const std::atomic<bool>* cancel = nullptr;  // set (e.g. from a signal handler) to stop: throws Interrupted
  // Glb and Rig carry the input's materials (and, for Rig, everything else) over:
  const tinygltf::Model* model = nullptr;  // the parsed input the Character was built from
  std::string input_path;                  // locates external images; names the rig file
  MorphStorage rig_storage = MorphStorage::Sparse;
};

struct BakeSummary {
  std::string clip_name;           // empty when the file has no animation (bind pose)
  size_t frames = 0;
  double max_abs_skinned_drift = 0;  // over frames, of skinned_drift
  double max_abs_drift = 0;        // over frames, of corrected_drift
  double max_abs_exact_drift = 0;  // over frames, of exact_drift (oracle on)
  double seconds = 0;
  std::string report_path;
  std::string rig_path;            // format Rig: the .glb written
  std::vector<FrameRow> rows;
  std::vector<std::string> warnings;
};

/// Called after each finished frame with (frames done, frames in all); from
/// worker threads, one call at a time.
using ProgressFn = std::function<void(size_t, size_t)>;

/// Checks options and output folder, then bakes. Throws InputError (bad
/// options or input), OutputError (cannot write), Interrupted (cancelled).
BakeSummary bake(const Character& ch, const BakeOptions& options, const ProgressFn& progress = {});

/// Per closed component of one frame (topo.closed_components order).
struct ComponentRow {
  double target = 0, skinned = 0, corrected = 0, exact = NAN;
  double max_displacement = 0, sum_sq_displacement = 0;
  uint32_t vertices = 0;  // glTF vertices of the component
  CorrectionSkip skip = CorrectionSkip::None;
};

/// One frame's worth of work and buffers (allocated once, reused per frame).
class FrameEvaluator {
public:
  /// `corrector` may be null (no correction). `reference` says what each
  /// component is held to; for FirstFrame, `first_frame_volumes` (one per closed
  /// component) gives the volumes.
  FrameEvaluator(const Character& ch, const Topology& topo, const VolumeCorrector* corrector, bool oracle,
                 ReferenceVolume reference = ReferenceVolume::Scaled,
                 const std::vector<double>& first_frame_volumes = {});
  ~FrameEvaluator();

  /// Poses, skins, corrects and measures the frame at `time`; fills `row` (but row.frame).
  void evaluate(const Clip* clip, double time, FrameRow& row);

  /// Round the output positions to float32 (glb output) before measuring them.
  void set_float32_output(bool on);
  /// Also compute, per frame, the correction mapped to bind space (the rig
  /// output's morph deltas; bind_space_delta), 3 per vertex, zero where
  /// nothing moved.
  void set_bind_deltas(bool on);
  const std::vector<double>& bind_deltas() const { return deltas_; }
  /// Vertices of the last frame whose blended skinning matrix was
  /// near-singular, so that a damped inverse was used for their delta.
  size_t damped_deltas() const { return damped_; }

  /// The frame's output positions (3 per vertex, glTF order) and normals.
  const std::vector<double>& positions() const { return positions_; }
  const std::vector<double>& normals();
  const Pose& pose() const { return pose_; }
  const std::vector<ComponentRow>& components() const { return components_; }

private:
  double morphed_rest_volume(const Component& c);

  const Character& ch_;
  const Topology& topo_;
  const VolumeCorrector* corrector_;
  ReferenceVolume reference_;
  std::vector<double> first_frame_;
  Pose pose_;
  std::vector<double> positions_, welded_, normals_, normal_scratch_, dets_, exact_, morphed_rest_;
  std::vector<ComponentRow> components_;
  std::vector<uint32_t> closed_index_;
  std::vector<std::vector<std::pair<uint32_t, double>>> shares_;  // per closed component: joint_area_shares  // component -> index in closed_components, or UINT32_MAX
  std::unique_ptr<VolumeCorrector::Workspace> workspace_;
  std::unique_ptr<ExactVolume> oracle_;
  bool normals_valid_ = false;
  bool float32_ = false, want_deltas_ = false;
  std::vector<double> deltas_;
  std::vector<uint32_t> delta_vertices_;  // vertices whose delta is non-zero this frame
  size_t damped_ = 0;
};

}  // namespace volskin
