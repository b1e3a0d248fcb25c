// One frame's work -- pose, skin, correct, measure -- with buffers allocated
// once and reused, so that a worker evaluates any number of frames with no
// allocation. Frames are independent: any order gives the same numbers.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/pose.h"
#include "volskin/report.h"
#include "volskin/skinning.h"
#include "volskin/topology.h"

namespace volskin {

class ExactVolume;
class FastExactVolume;
class TargetVolumes;
struct TriangleRange;

/// A frame evaluator's options. The defaults are bake()'s: EvaluatorOptions{}
/// is evaluator_options(BakeOptions{}) (bake.h, the one mapping from bake
/// options; tested), so that FrameEvaluator(ch) evaluates a frame exactly as a
/// default bake() does.
struct EvaluatorOptions {
  bool oracle = true;   // exact volume of the positions as written (the fast exact path; BakeOptions::exact_check)
  bool cgal = false;    // with oracle: computed by CGAL instead (the oracle of the fast path; slow)
  ReferenceVolume reference = ReferenceVolume::Scaled;
  std::vector<double> first_frame_volumes;  // FirstFrame: one per closed component
  // What the output file makes of the positions (e.g. float32 rounding for
  // glb), applied before they are measured; empty: doubles as computed.
  std::function<void(double* positions)> quantize;
  bool bind_deltas = false;     // also map the correction back to bind space (the rig's morph deltas)
  // The base skinning (skinning.h), shared by several evaluators (bake()'s
  // workers); must outlive the evaluator. Null: the evaluator builds its own
  // from `skinning` (nothing to build for LBS).
  const Skinner* skinner = nullptr;
  bool keep_lbs = false;        // keep the plain LBS positions of every frame (lbs_positions())
  bool keep_base = false;       // keep the base skinning's positions before the correction (base_positions())
  SkinningOptions skinning;     // the base skinning where `skinner` is null (BakeOptions::skinning)
  // The rest-time set-up of FrameEvaluator(ch, options) (the other constructor
  // is given the topology and the corrector as built): the correction (method
  // None: none) and the topology's close_holes, as BakeOptions has them.
  CorrectionOptions correction;
  bool close_holes = true;
};

class FrameEvaluator {
public:
  /// Builds what bake() builds once per character before its frames: the
  /// topology (options.close_holes), the corrector (options.correction; none
  /// with method None) and the base skinning (options.skinning, unless
  /// options.skinner is given). With default options every frame is the one a
  /// default bake() gives: the same positions, volumes and drifts. `ch` must
  /// outlive the evaluator. Throws OptionError for a bad correction, skinning
  /// or first_frame_volumes option (reference FirstFrame needs one volume per
  /// closed part: the skinned volumes of the clip's first frame, as
  /// components() gives them from an evaluator with reference Bind), InputError
  /// as build_topology and VolumeCorrector do.
  explicit FrameEvaluator(const Character& ch, const EvaluatorOptions& options = {});
  /// With the topology and corrector built by the caller (shared by several
  /// evaluators): `corrector` may be null (no correction); options.correction
  /// and options.close_holes are not used. `ch`, `topo` and `corrector` must
  /// outlive the evaluator.
  FrameEvaluator(const Character& ch, const Topology& topo, const VolumeCorrector* corrector,
                 const EvaluatorOptions& options = {});
  ~FrameEvaluator();

  /// Poses, skins, corrects and measures the frame at `time`; fills `row` (but row.frame).
  void evaluate(const Clip* clip, double time, FrameRow& row);

  /// The frame's output positions (3 per vertex, glTF order) and normals.
  const std::vector<double>& positions() const { return positions_; }
  const std::vector<double>& normals();
  /// Plain LBS positions of the last frame (3 per vertex): kept with
  /// options.keep_lbs, or whenever the base skinning is not LBS and bind
  /// deltas are wanted (the rig plays over glTF's LBS); empty otherwise.
  const std::vector<double>& lbs_positions() const { return lbs_; }
  /// The base skinning's positions of the last frame before the correction
  /// (3 per vertex): kept with options.keep_base; empty otherwise.
  const std::vector<double>& base_positions() const { return base_; }
  /// With options.bind_deltas: the final shape's offset from plain LBS mapped to bind space
  /// (bind_space_delta), 3 per vertex, zero where nothing moved.
  const std::vector<double>& bind_deltas() const { return deltas_; }
  /// Vertices of the last frame whose blended skinning matrix was
  /// near-singular, so that a damped inverse was used for their delta.
  size_t damped_deltas() const { return damped_; }
  const Pose& pose() const { return pose_; }
  /// The topology and corrector the evaluator uses (its own, or the caller's).
  const Topology& topology() const { return topo_; }
  const VolumeCorrector* corrector() const { return corrector_; }
  /// Seconds spent in exact volumes, over all frames this evaluator evaluated.
  double exact_seconds() const { return exact_seconds_; }
  /// Per closed component (topo.closed_components order).
  const std::vector<ComponentRow>& components() const { return components_; }

private:
  struct Owned;  // what FrameEvaluator(ch, options) built: topology, corrector
  FrameEvaluator(const Character& ch, std::unique_ptr<Owned> owned, const EvaluatorOptions& options);
  static std::unique_ptr<Owned> build(const Character& ch, const EvaluatorOptions& options);
  void skin();
  void set_targets_and_correct();
  void apply_correction(double& max_sq, double& sum_sq);
  void base_offsets_to_bind_space();
  void fill_row(double time, double max_sq, double sum_sq, FrameRow& row);

  const Character& ch_;
  const Topology& topo_;
  const VolumeCorrector* corrector_;
  EvaluatorOptions options_;
  Pose pose_;
  std::vector<double> positions_, welded_, normals_, normal_scratch_, exact_, lbs_, base_;
  std::vector<ComponentRow> components_;
  std::vector<uint32_t> closed_index_;  // component -> index in closed_components, or UINT32_MAX
  std::unique_ptr<TargetVolumes> targets_;
  struct TargetScratch;
  std::unique_ptr<TargetScratch> target_scratch_;
  std::unique_ptr<VolumeCorrector::Workspace> workspace_;
  struct SkinScratch;
  std::unique_ptr<SkinScratch> skin_scratch_;
  std::unique_ptr<ExactVolume> oracle_;
  std::unique_ptr<FastExactVolume> fast_exact_;
  std::vector<TriangleRange> exact_ranges_;  // per closed component: its triangles in topo.component_triangles
  double exact_seconds_ = 0;
  bool normals_valid_ = false;
  std::vector<double> deltas_;
  std::vector<uint32_t> delta_vertices_;  // vertices whose delta is non-zero this frame
  size_t damped_ = 0;
  double lbs_volume_ = NAN;  // a base other than LBS: the closed parts' volume under plain LBS
  std::unique_ptr<Skinner> own_skinner_;  // options.skinner null and a base other than LBS
  std::unique_ptr<Owned> owned_;
};

}  // namespace volskin
