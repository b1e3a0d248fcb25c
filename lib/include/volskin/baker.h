// A bake in two phases. Building a Baker checks the model options and sets up,
// once per character, what every frame shares: the topology (parts, caps),
// the volume corrector (its factorised systems) and the base skinning (CoR's
// centres). run() then bakes any frames of any clip into any output, as many
// times as wanted; a frame list, a farm task and each clip of
// `--animation all` are run() calls on one Baker.
//
//   volskin::Baker baker(ch, model_options);
//   volskin::FrameSelection walk;  walk.animation = "Walk";
//   volskin::OutputOptions out;    out.output_dir = "out/walk";  out.format = volskin::OutputFormat::Glb;
//   baker.run(walk, out);
//   walk.animation = "Run";  out.output_dir = "out/run";
//   baker.run(walk, out);
//
// bake() (bake.h) is the one-off: BakeOptions are all four concerns at once.
#pragma once

#include <memory>

#include "volskin/bake.h"
#include "volskin/bake_options.h"
#include "volskin/character.h"
#include "volskin/frame_evaluator.h"
#include "volskin/topology.h"

namespace volskin {

/// What a bake of `options` is refused for before any set-up: the options
/// (validate), the clip, its grid and the frames selected, the work limits
/// from the counts. bake() and the CLI check it before building a Baker.
/// Throws as bake().
void check_bake(const Character& ch, const BakeOptions& options);

class Baker {
public:
  /// Checks `model` and `limits` (OptionError) and sets up. `ch` must outlive
  /// the Baker (and carry its input document for glb, rig and vat output).
  /// Throws InputError (a strict bake of an open part, ...).
  Baker(const Character& ch, const ModelOptions& model, const WorkLimits& limits = {});
  /// The model and limits of `options`.
  Baker(const Character& ch, const BakeOptions& options);
  ~Baker();
  Baker(const Baker&) = delete;
  Baker& operator=(const Baker&) = delete;

  /// Bakes `frames` into `output`, as bake() with this Baker's model options
  /// and limits: checks the selection and the output (OptionError), the work
  /// limits (LimitError) and the output folder (locked while it runs), then
  /// writes the frames and the report. A frame list (frames.frames) is baked
  /// run by run and merged. Safe to call from several threads at once for
  /// different outputs (each call owns its buffers). Throws as bake().
  BakeSummary run(const FrameSelection& frames, const OutputOptions& output, const ProgressFn& progress = {}) const;

  /// run() in memory: the frames to `on_frame` in order, the report as the
  /// summary's rows, nothing written (bake_to_memory). `frames` is a range
  /// (no frame list).
  BakeSummary run_to_memory(const FrameSelection& frames, const FrameCallback& on_frame,
                            const ProgressFn& progress = {}) const;

  /// A frame evaluator for `clip` (null: the rest pose) set up as run()'s
  /// workers are: the same frames bit for bit, one at a time, at any time
  /// (FirstFrame's volumes from the clip's first frame). It refers to this
  /// Baker, which must outlive it.
  std::unique_ptr<FrameEvaluator> make_evaluator(const Clip* clip) const;

  /// The options it was built with (model and limits; the selection and
  /// output at their defaults).
  const BakeOptions& options() const;
  const Character& character() const;
  /// The parts, as the bake sees them (caps included with close_holes).
  const Topology& topology() const;
  /// The set-up's own summary: parts, closed parts, their vertex share,
  /// rest-time warnings and the verdict, and the set-up's seconds.
  const BakeSummary& set_up() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace volskin
