// The Python module's Baker, in C++: the library's Baker (baker.h), set up
// once, its frames one at a time (make_evaluator) or baked (run), so that a
// frame here is the CLI's frame bit for bit.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "volskin/bake.h"
#include "volskin/baker.h"
#include "volskin/character.h"
#include "volskin/correction.h"
#include "volskin/frame_evaluator.h"
#include "volskin/report.h"
#include "volskin/topology.h"

namespace volskin_py {

/// A loaded character and its topology as bake() builds it by default (holes closed).
struct LoadedCharacter {
  volskin::Character ch;
  volskin::Topology topo;
};
std::shared_ptr<LoadedCharacter> load(const std::string& path);

/// One evaluated frame, owning its arrays.
struct FrameResult {
  size_t index = 0;  // grid index (frames()), or 0 for Baker.frame(t)
  double time = 0;
  std::vector<double> positions, normals;  // 3 per vertex, glTF order
  volskin::FrameRow row;
  std::vector<volskin::ComponentRow> components;
};

class Baker {
public:
  /// The rest-time work (topology, corrector, CoR centres: volskin::Baker)
  /// with bake()'s defaults for everything `options` leaves alone.
  Baker(std::shared_ptr<const LoadedCharacter> ch, const volskin::BakeOptions& options);
  ~Baker();

  const volskin::BakeOptions& options() const { return options_; }
  const LoadedCharacter& character() const { return *ch_; }
  std::shared_ptr<const LoadedCharacter> character_ptr() const { return ch_; }
  const volskin::Topology& topology() const { return baker_->topology(); }
  const volskin::Clip* clip(const std::string& spec) const;
  /// The clip's frame grid at `fps` (the CLI's: frame_times, max_frames checked).
  std::vector<double> times(const volskin::Clip* clip, double fps) const;

  /// An evaluator for `clip` set up as bake()'s workers are (FirstFrame's
  /// volumes from the clip's first frame).
  std::unique_ptr<volskin::FrameEvaluator> make_evaluator(const volskin::Clip* clip) const;
  /// Evaluates into `out` (copies the evaluator's buffers). Thread-safe for
  /// different evaluators.
  static void evaluate(volskin::FrameEvaluator& eval, const volskin::Clip* clip, size_t index, double time,
                       bool normals, FrameResult& out);
  /// Baker.frame(t): one shared evaluator, one call at a time.
  void frame(const volskin::Clip* clip, double time, bool normals, FrameResult& out);

  /// bake() with these options and `call` (format, output folder...): what the CLI writes.
  volskin::BakeSummary bake(volskin::BakeOptions call, std::atomic<bool>& cancel,
                            const volskin::ProgressFn& progress) const;

private:
  std::shared_ptr<const LoadedCharacter> ch_;
  volskin::BakeOptions options_;
  std::unique_ptr<volskin::Baker> baker_;
  std::mutex frame_mutex_;
  const volskin::Clip* frame_clip_ = nullptr;
  std::unique_ptr<volskin::FrameEvaluator> frame_eval_;
};

}  // namespace volskin_py
